# Floating point must follow the reference's float32 recipe step by step: no contraction into
# FMA except where the code calls std::fma explicitly, and no value-changing optimisations
# (-fno-trapping-math changes no value; it lets loops with comparisons vectorise).
add_compile_options(-ffp-contract=off -fno-fast-math -fno-trapping-math)

# The project's warnings (errors with DEPTH_HINTS_WERROR), linked PRIVATE by every target it
# compiles and by no one else's code; depth_hints_check_warnings() below enforces it.
add_library(dh_warnings INTERFACE)
target_compile_options(dh_warnings INTERFACE -Wall -Wextra)
if(DEPTH_HINTS_WERROR)
  target_compile_options(dh_warnings INTERFACE -Werror)
endif()

# depth_hints_check_warnings(<dir>): a configure error naming each target compiled in <dir> or
# below that does not link dh_warnings.
function(depth_hints_check_warnings dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    get_target_property(links ${target} LINK_LIBRARIES)
    if(type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$"
       AND NOT "dh_warnings" IN_LIST links)
      message(FATAL_ERROR "${target} (${dir}) must link dh_warnings PRIVATE "
        "(cmake/CompilerOptions.cmake)")
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdir IN LISTS subdirs)
    depth_hints_check_warnings(${subdir})
  endforeach()
endfunction()

# The binary targets the x86-64 baseline, so that it runs on every node of a cluster. The hot
# kernels (the native SGBM's, the fusion's) are compiled a second time with
# DEPTH_HINTS_AVX2_FLAGS and chosen at run time (lib/util/cpu_features.h); both copies give the
# same bits (-ffp-contract=off holds in both: FMA only where the code asks for it, and the
# instruction rounds as libm's fma does).
include(CheckCXXCompilerFlag)
set(DEPTH_HINTS_AVX2_FLAGS -mavx2 -mfma)
check_cxx_compiler_flag("-mavx2 -mfma" DEPTH_HINTS_HAS_AVX2)
if(DEPTH_HINTS_HAS_AVX2)
  add_compile_definitions(DEPTH_HINTS_HAS_AVX2_KERNELS=1)
else()
  add_compile_definitions(DEPTH_HINTS_HAS_AVX2_KERNELS=0)
endif()

# depth_hints_isa_objects(<name> <source> <define> <out-var>): <source> as OBJECT libraries
# <name>_baseline and, where the compiler has AVX2, <name>_avx2 (with DEPTH_HINTS_AVX2_FLAGS);
# <define> is set to the copy's name (baseline, avx2), which the source uses as its namespace.
# The object files are appended to <out-var>. Such a source must not instantiate a template or
# an inline function that other files also use (the linker could hand its AVX2 copy to baseline
# callers): plain loops, internal helpers and compiler builtins only.
function(depth_hints_isa_objects name source define out_var)
  set(isas baseline)
  if(DEPTH_HINTS_HAS_AVX2)
    list(APPEND isas avx2)
  endif()
  set(objects ${${out_var}})
  foreach(isa IN LISTS isas)
    add_library(${name}_${isa} OBJECT ${source})
    target_compile_definitions(${name}_${isa} PRIVATE ${define}=${isa})
    target_include_directories(${name}_${isa} PRIVATE ${PROJECT_SOURCE_DIR}/lib)
    target_link_libraries(${name}_${isa} PRIVATE dh_warnings)
    if(isa STREQUAL "avx2")
      target_compile_options(${name}_${isa} PRIVATE ${DEPTH_HINTS_AVX2_FLAGS})
    endif()
    list(APPEND objects $<TARGET_OBJECTS:${name}_${isa}>)
  endforeach()
  set(${out_var} ${objects} PARENT_SCOPE)
endfunction()

# For a build that only ever runs on the machine that made it: everything with this machine's
# instruction sets.
option(DEPTH_HINTS_NATIVE_ARCH "Compile all code for this machine's CPU (-march=native)" OFF)
if(DEPTH_HINTS_NATIVE_ARCH)
  add_compile_options(-march=native)
endif()
