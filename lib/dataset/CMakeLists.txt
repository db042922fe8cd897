add_library(dh_dataset STATIC
  calibration.cc
  csv.cc
  csv_manifest.cc
  hint_camera.cc
  image_id.cc
  input_text.cc
  kitti_2015_layout.cc
  kitti_layout.cc
  manifest_lines.cc
  missing_images.cc
  middlebury_2014_layout.cc
  split_list.cc
  stereo_manifest.cc
)
target_include_directories(dh_dataset PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_dataset PUBLIC dh_util fmt::fmt ${OpenCV_LIBS} PRIVATE OpenSSL::Crypto)
target_link_libraries(dh_dataset PRIVATE dh_warnings)
