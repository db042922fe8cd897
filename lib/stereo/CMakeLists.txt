add_library(dh_stereo STATIC
  sgbm_sweep.cc
  sweep_config.cc
)
target_include_directories(dh_stereo PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_stereo PUBLIC dh_dataset ${OpenCV_LIBS} TBB::tbb)
