# What every stage may use: progress reporting, timing, memory.
add_library(dh_util STATIC
  memory.cc
  progress.cc
)
target_include_directories(dh_util PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(dh_util PRIVATE fmt::fmt)
