# One static library per pipeline stage, each linking exactly the lib/ folders it includes
# (tests/lib_graph_test.sh checks both): data flows dataset -> image -> stereo -> fusion -> store
# -> report / eval; pipeline composes them; train reads stores; util serves every stage.
add_subdirectory(util)
add_subdirectory(dataset)
add_subdirectory(synthetic)  # the built-in synthetic street, written in the KITTI raw layout
add_subdirectory(image)
add_subdirectory(stereo)
add_subdirectory(fusion)
add_subdirectory(store)
add_subdirectory(pipeline)
add_subdirectory(report)
add_subdirectory(eval)  # scores hints and predictions against LiDAR and disparity ground truth
if(DEPTH_HINTS_BUILD_TRAINER)
  add_subdirectory(train)  # LibTorch: the depth network, its losses and training loop
endif()
