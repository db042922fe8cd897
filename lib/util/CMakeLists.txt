# What every stage may use: progress reporting, timing, memory, the CPU's instruction sets.
add_library(dh_util STATIC
  cpu_features.cc
  memory.cc
  output_file.cc
  progress.cc
)
target_include_directories(dh_util PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_util PRIVATE fmt::fmt)
target_link_libraries(dh_util PRIVATE dh_warnings)
