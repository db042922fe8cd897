# The built-in synthetic street (KITTI raw layout with exact disparity): the scene, its procedural
# textures, ray tracing and shading, and the writer of a sequence.
add_library(dh_synthetic STATIC
  ray_tracing.cc
  render.cc
  scene.cc
  shading.cc
  synthetic_sequence.cc
)
target_include_directories(dh_synthetic PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_synthetic PUBLIC dh_dataset dh_util ${OpenCV_LIBS} PRIVATE fmt::fmt TBB::tbb)
target_link_libraries(dh_synthetic PRIVATE dh_warnings)
