# The native SGBM kernels, compiled once per instruction set (sgbm_kernels.cc explains why this
# is safe); native_sgbm.cc picks one at run time.
depth_hints_isa_objects(sgbm_kernels sgbm_kernels.cc DEPTH_HINTS_SGBM_ISA stereo_kernel_objects)
# Its internal helpers pass 32-byte vectors by value; no call crosses the file, so -Wpsabi's ABI
# note does not apply.
target_compile_options(sgbm_kernels_baseline PRIVATE -Wno-psabi)

add_library(dh_stereo STATIC
  native_sgbm.cc
  speckle_filter.cc
  sgbm_sweep.cc
  sweep_config.cc
  ${stereo_kernel_objects}
)
target_include_directories(dh_stereo PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_stereo PUBLIC dh_dataset dh_util ${OpenCV_LIBS} TBB::tbb)
target_link_libraries(dh_stereo PRIVATE dh_warnings)
