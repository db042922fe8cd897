# The commands every depth-hints binary has.
set(DEPTH_HINTS_COMMON_SOURCES
  evaluate_command.cc
  options.cc
)

add_executable(depth-hints
  ${DEPTH_HINTS_COMMON_SOURCES}
  bench_command.cc
  export_command.cc
  generate_command.cc
  inspect_command.cc
  main.cc
  merge_command.cc
  picture_command.cc
  sample_command.cc
  split_command.cc
  trainer_handover.cc
  verify_command.cc
)
target_include_directories(depth-hints PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(depth-hints PRIVATE dh_pipeline dh_report dh_eval dh_synthetic dh_util CLI11::CLI11
  fmt::fmt nlohmann_json::nlohmann_json dh_warnings)
target_compile_definitions(depth-hints PRIVATE DEPTH_HINTS_VERSION="${PROJECT_VERSION}")

# `--target depth-hints` builds the tool alone, without LibTorch code; depth-hints-all builds it
# and the trainer (when built), as `all`, `cmake --install` and cpack do.
add_custom_target(depth-hints-all)
add_dependencies(depth-hints-all depth-hints)

# The trainer's commands, in a binary of their own because LibTorch takes seconds to load;
# depth-hints hands train, predict and evaluate --checkpoint over to it.
if(DEPTH_HINTS_BUILD_TRAINER)
  add_executable(depth-hints-train
    ${DEPTH_HINTS_COMMON_SOURCES}
    evaluate_checkpoint.cc
    predict_command.cc
    train_command.cc
    trainer_main.cc
  )
  target_include_directories(depth-hints-train PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(depth-hints-train PRIVATE dh_train dh_pipeline dh_report dh_eval dh_util
    CLI11::CLI11 fmt::fmt dh_warnings)
  target_compile_definitions(depth-hints-train PRIVATE DEPTH_HINTS_VERSION="${PROJECT_VERSION}"
    DEPTH_HINTS_WITH_TRAINER)
  add_dependencies(depth-hints-all depth-hints-train)
endif()
