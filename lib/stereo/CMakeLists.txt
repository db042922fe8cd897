# The native SGBM kernels, compiled once per instruction set (sgbm_kernels.cc explains why this
# is safe); native_sgbm.cc picks one at run time.
add_library(sgbm_kernels_baseline OBJECT sgbm_kernels.cc)
target_compile_definitions(sgbm_kernels_baseline PRIVATE DEPTH_HINTS_SGBM_ISA=baseline)
# Its internal helpers pass 32-byte vectors by value; no call crosses the file, so -Wpsabi's ABI
# note does not apply.
target_compile_options(sgbm_kernels_baseline PRIVATE -Wno-psabi)
set(stereo_kernel_objects $<TARGET_OBJECTS:sgbm_kernels_baseline>)
if(DEPTH_HINTS_HAS_AVX2)
  add_library(sgbm_kernels_avx2 OBJECT sgbm_kernels.cc)
  target_compile_definitions(sgbm_kernels_avx2 PRIVATE DEPTH_HINTS_SGBM_ISA=avx2)
  target_compile_options(sgbm_kernels_avx2 PRIVATE ${DEPTH_HINTS_AVX2_FLAGS})
  list(APPEND stereo_kernel_objects $<TARGET_OBJECTS:sgbm_kernels_avx2>)
endif()
foreach(kernels sgbm_kernels_baseline sgbm_kernels_avx2)
  if(TARGET ${kernels})
    target_include_directories(${kernels} PRIVATE ${PROJECT_SOURCE_DIR}/lib)
  endif()
endforeach()

add_library(dh_stereo STATIC
  native_sgbm.cc
  sgbm_sweep.cc
  sweep_config.cc
  ${stereo_kernel_objects}
)
target_include_directories(dh_stereo PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_compile_definitions(dh_stereo PRIVATE
  DEPTH_HINTS_HAS_AVX2_KERNELS=$<BOOL:${DEPTH_HINTS_HAS_AVX2}>)
target_link_libraries(dh_stereo PUBLIC dh_dataset ${OpenCV_LIBS} TBB::tbb)
