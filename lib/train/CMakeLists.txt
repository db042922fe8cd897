# The LibTorch trainer: depth network, stereo/Depth Hints losses, data loading, training loop,
# prediction and its scores (with lib/eval). Built only with DEPTH_HINTS_BUILD_TRAINER.
add_library(dh_train STATIC
  depth_network.cc
  depth_predictor.cc
  network_evaluation.cc
  stereo_losses.cc
  trainer.cc
  training_data.cc
)
target_include_directories(dh_train PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_train PUBLIC ${TORCH_LIBRARIES} dh_eval dh_store dh_image dh_synthetic dh_dataset
  dh_util PRIVATE nlohmann_json::nlohmann_json fmt::fmt TBB::tbb ZLIB::ZLIB)
target_link_libraries(dh_train PRIVATE dh_warnings)
