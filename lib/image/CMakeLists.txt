# The resize's inner sum, compiled once per instruction set (resample_kernels.cc explains why this
# is safe); pillow_resize.cc picks one at run time.
depth_hints_isa_objects(resample_kernels resample_kernels.cc DEPTH_HINTS_RESAMPLE_ISA
  image_kernel_objects)

find_package(JPEG REQUIRED)  # the entropy-coded data of JPEGs is checked before OpenCV decodes
find_package(xtensor REQUIRED)  # .npy files (npy_image.cc)

add_library(dh_image STATIC
  disparity_file.cc
  image_header.cc
  image_io.cc
  npy_image.cc
  pillow_resize.cc
  stereo_pair.cc
  ${image_kernel_objects}
)
target_include_directories(dh_image PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_image PUBLIC dh_dataset dh_util ${OpenCV_LIBS} PRIVATE fmt::fmt ZLIB::ZLIB JPEG::JPEG xtensor)
target_link_libraries(dh_image PRIVATE dh_warnings)
