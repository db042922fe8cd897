add_library(dh_pipeline STATIC
  benchmark.cc
  cross_checked_hints.cc
  evaluation_tables.cc
  extra_candidate.cc
  generate_inputs.cc
  generate_pipeline.cc
  generate_summary.cc
  hint_job.cc
  inspection_curves.cc
  shard.cc
  stop_signals.cc
)
target_include_directories(dh_pipeline PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_pipeline PUBLIC dh_report dh_eval dh_store dh_fusion dh_stereo dh_image dh_dataset dh_util
  TBB::tbb PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
target_link_libraries(dh_pipeline PRIVATE dh_warnings)
