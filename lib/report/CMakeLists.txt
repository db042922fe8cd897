add_library(dh_report STATIC
  bar_chart.cc
  base_image.cc
  colour_scale.cc
  drawing.cc
  hint_picture.cc
  inspection_pictures.cc
  inspection_report.cc
  report_table.cc
  store_inspection.cc
)
target_include_directories(dh_report PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_report PUBLIC dh_store dh_fusion dh_image dh_dataset dh_util ${OpenCV_LIBS}
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
target_link_libraries(dh_report PRIVATE dh_warnings)
