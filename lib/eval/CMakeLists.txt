add_library(dh_eval STATIC
  confidence_evaluation.cc
  depth_evaluation.cc
  depth_metrics.cc
  disparity_evaluation.cc
  disparity_ground_truth.cc
  disparity_metrics.cc
  hint_depth.cc
  hint_error_map.cc
  layout_truth.cc
  lidar_ground_truth.cc
  report_fields.cc
  sparsification.cc
  store_evaluation.cc
)
target_include_directories(dh_eval PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_eval PUBLIC dh_store dh_stereo dh_image dh_dataset dh_util fmt::fmt
  nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_link_libraries(dh_eval PRIVATE dh_warnings)
