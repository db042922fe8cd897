# Floating point must follow the reference's float32 recipe step by step: no contraction into
# FMA except where the code calls std::fma explicitly, and no value-changing optimisations
# (-fno-trapping-math changes no value; it lets loops with comparisons vectorise).
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math -fno-trapping-math)
if(DEPTH_HINTS_WERROR)
  add_compile_options(-Werror)
endif()

# std::fma must be a single instruction to be fast; enable the instruction sets this machine has.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx2 -mfma" DEPTH_HINTS_HAS_AVX2_FMA)
if(DEPTH_HINTS_HAS_AVX2_FMA AND NOT DEPTH_HINTS_PORTABLE)
  add_compile_options(-mavx2 -mfma)
endif()
