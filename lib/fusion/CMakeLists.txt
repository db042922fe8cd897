add_library(dh_fusion STATIC
  fusion.cc
)
target_include_directories(dh_fusion PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_fusion PUBLIC dh_dataset ${OpenCV_LIBS})
