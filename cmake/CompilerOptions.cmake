# Floating point must follow the reference's float32 recipe step by step: no contraction into
# FMA except where the code calls std::fma explicitly, and no value-changing optimisations
# (-fno-trapping-math changes no value; it lets loops with comparisons vectorise).
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math -fno-trapping-math)
if(DEPTH_HINTS_WERROR)
  add_compile_options(-Werror)
endif()

# The binary targets the x86-64 baseline, so that it runs on every node of a cluster. Code with
# an AVX2 copy (the native SGBM kernels) is compiled a second time with DEPTH_HINTS_AVX2_FLAGS
# and chosen at run time; both copies give the same bits.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx2" DEPTH_HINTS_HAS_AVX2)
set(DEPTH_HINTS_AVX2_FLAGS -mavx2)

# For a build that only ever runs on the machine that made it: everything with this machine's
# instruction sets (the fusion's std::fma as one instruction: measured 1.7x faster fusion).
option(DEPTH_HINTS_NATIVE_ARCH "Compile all code for this machine's CPU (-march=native)" OFF)
if(DEPTH_HINTS_NATIVE_ARCH)
  add_compile_options(-march=native)
endif()
