# The fusion's per-row arithmetic, compiled once per instruction set (fusion_kernels.cc explains
# why this is safe); fusion.cc picks one at run time.
depth_hints_isa_objects(fusion_kernels fusion_kernels.cc DEPTH_HINTS_FUSION_ISA
  fusion_kernel_objects)

add_library(dh_fusion STATIC
  confidence.cc
  cross_check.cc
  fusion.cc
  fusion_options.cc
  fusion_warp.cc
  ${fusion_kernel_objects}
)
target_include_directories(dh_fusion PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_fusion PUBLIC dh_dataset dh_util ${OpenCV_LIBS})
target_link_libraries(dh_fusion PRIVATE dh_warnings)
