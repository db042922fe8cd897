add_library(dh_image STATIC
  image_header.cc
  image_io.cc
  pillow_resize.cc
  stereo_pair.cc
)
target_include_directories(dh_image PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_image PUBLIC dh_dataset ${OpenCV_LIBS} PRIVATE fmt::fmt)
