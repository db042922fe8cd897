find_package(GTest REQUIRED)
include(GoogleTest)

add_library(dh_test_support STATIC test_support.cc)
target_include_directories(dh_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dh_test_support PUBLIC GTest::gtest PRIVATE dh_warnings)
target_compile_definitions(dh_test_support PRIVATE
  DEPTH_HINTS_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  DEPTH_HINTS_BINARY="$<TARGET_FILE:depth-hints>"
  DEPTH_HINTS_SYSTEM_PYTHON="/usr/bin/python3")

# ctest labels (docs/testing.md): every test is `unit`, `integration` (runs the depth-hints
# binary, or a stage chain end to end on real data) or `system` (needs Slurm daemons, Chromium,
# Python or qemu). A test gets its folder's label (apps: integration, the rest: unit) unless it
# matches a gtest pattern below; system wins over integration.
set(system_tests
  Slurm.*                                               # munged, slurmctld, slurmd
  InspectTest.ThePicturePageRendersInHeadlessChromium   # chromium
  # /usr/bin/python3 with h5py, numpy, PIL:
  Readers.* PillowReferenceTest.* H5pyCompatTest.* NpyExportTest.WritesWhatNumpySaveWrites
  HintEncodingTest.ChunksDecodeThroughHdf5sFiltersAndAreSmallerThanItsOwn
  HintEncodingTest.SzipChunksRoundTripAndAreHdf5sOwnBytes
  HintStoreTest.ReaderRejectsOtherHdf5FilesAndSchemaVersions
  HintStoreTest.ReadsSchema1StoresWithoutCalibration
  HintStoreTest.Schema3AttributesRoundTripAndAnUnknownHoleRuleIsRefused
  VerifyTest.ACorruptChunkNamesItsImage VerifyTest.AnIndexThatDisagreesWithTheDataNamesEachImage
  VerifyTest.AMissingChunkOrAMissingAttributeIsDamage VerifyTest.AFileThatIsNotAStoreIsDamaged
  VerifyTest.FailedImagesAreListedWithTheirReason VerifyTest.APartialStoreWithPendingRowsIsIncomplete
  VerifyTest.EveryCommandThatReadsAStoreRefusesAFlippedAttributeOrIndexBit
  Merge.NegativeShardRowRangesAreRefused
)
set(integration_tests
  StereoCorpusTest.*         # depth-hints generate/verify/inspect/evaluate on KITTI 2015, Middlebury
  DisparityBenchmarkTest.*   # sweep + fusion + scores on the shared KITTI 2015 / Middlebury frames
  # Both matchers on every shared KITTI pair and on KITTI 2015 / Middlebury (minutes):
  NativeSgbm.EqualsOpenCvOnSharedKitti* NativeSgbm.EqualsOpenCvOnKitti2015AndMiddleburyAtNativeSize
  # The trainer's loop end to end (hundreds of steps; minutes on 2 cores):
  Training.StepsOnOneSyntheticPairDriveTheLossDownAndTheDepthTowardTheTruth
  Training.CheckpointResumeGivesTheSameNextStep
)

# tests/labels_test.sh (ctest Labels.*) fails when a test body starts the binary but is unit,
# or starts Python, Chromium or Slurm but is not system.

# Which tests of `target` get `label`: gtest_discover_tests once per label, with a filter.
function(dh_discover_tests target default_label)
  list(JOIN system_tests ":" system_filter)
  list(JOIN integration_tests ":" integration_filter)
  set(extra ${ARGN})
  if(default_label STREQUAL "integration")
    set(filters system "${system_filter}" integration "-${system_filter}")
  else()
    set(filters system "${system_filter}" integration "${integration_filter}-${system_filter}"
      unit "-${system_filter}:${integration_filter}")
  endif()
  while(filters)
    list(POP_FRONT filters label filter)
    gtest_discover_tests(${target} TEST_FILTER "${filter}" DISCOVERY_TIMEOUT 120
      PROPERTIES TIMEOUT 1200 LABELS ${label} ${extra})
  endwhile()
endfunction()

# One test binary per folder; the folders mirror lib/ (and apps/ for the command line). Some
# tests make their inputs with later stages: fusion's with the sweep, eval's with the pipeline.
set(fusion_test_links dh_stereo dh_image dh_synthetic)
# The native matcher's equality tests read and resize images, and match synthetic frames.
set(stereo_test_links dh_image dh_synthetic)
set(synthetic_test_links dh_eval)  # reads the written disparity back with eval's KITTI reader
set(eval_test_links dh_pipeline)
set(store_test_links hdf5::hdf5)  # the integrity tests damage stores through HDF5 itself
foreach(stage util dataset synthetic image stereo fusion store pipeline report eval apps)
  file(GLOB stage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*_test.cc)
  if(NOT stage_sources)
    continue()
  endif()
  if(stage STREQUAL "apps")
    list(APPEND stage_sources ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_support.cc)
  endif()
  add_executable(${stage}_tests ${stage_sources})
  if(stage STREQUAL "apps")
    target_link_libraries(${stage}_tests PRIVATE dh_pipeline nlohmann_json::nlohmann_json)
    # The apps tests run depth-hints, which hands train and predict to depth-hints-train.
    add_dependencies(${stage}_tests depth-hints-all)
    dh_discover_tests(${stage}_tests integration)
  else()
    target_link_libraries(${stage}_tests PRIVATE dh_${stage} ${${stage}_test_links})
    dh_discover_tests(${stage}_tests unit)
  endif()
  target_link_libraries(${stage}_tests PRIVATE dh_test_support GTest::gtest_main dh_warnings)
endforeach()

# Kernel micro-benchmarks (Google Benchmark): tests/<stage>/*_benchmark.cc, one binary per
# stage (<stage>_benchmarks), built with the tests but not run by ctest (docs/testing.md). On by
# default when Google Benchmark is found.
find_package(benchmark QUIET)
option(DEPTH_HINTS_BUILD_BENCHMARKS "Build the micro-benchmarks (needs libbenchmark-dev)"
  ${benchmark_FOUND})
if(NOT benchmark_FOUND AND NOT DEPTH_HINTS_BUILD_BENCHMARKS)
  message(STATUS "Google Benchmark (libbenchmark-dev) not found: the micro-benchmarks are not "
    "built (./setup.sh test installs it)")
endif()
if(DEPTH_HINTS_BUILD_BENCHMARKS)
  if(NOT benchmark_FOUND)
    message(FATAL_ERROR "DEPTH_HINTS_BUILD_BENCHMARKS needs Google Benchmark: install "
      "libbenchmark-dev (./setup.sh test)")
  endif()
  if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
    message(WARNING "Benchmarks in a ${CMAKE_BUILD_TYPE} build measure unoptimised code")
  endif()
  foreach(stage dataset synthetic image stereo fusion store pipeline report eval)
    file(GLOB benchmark_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*_benchmark.cc)
    if(benchmark_sources)
      add_executable(${stage}_benchmarks ${benchmark_sources})
      target_link_libraries(${stage}_benchmarks PRIVATE dh_${stage} ${${stage}_test_links}
        benchmark::benchmark_main dh_warnings)
      target_compile_definitions(${stage}_benchmarks PRIVATE
        DEPTH_HINTS_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
    endif()
  endforeach()
endif()

# The trainer's tests, only when the trainer is built (LibTorch).
if(DEPTH_HINTS_BUILD_TRAINER)
  file(GLOB train_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/train/*_test.cc)
  add_executable(train_tests ${train_sources})
  target_link_libraries(train_tests PRIVATE dh_train dh_pipeline dh_test_support GTest::gtest_main
    dh_warnings)
  # As depth-hints-train does with mallopt: keep freed heap for torch's per-step blocks
  # (without it the training tests spend most of their time faulting pages back in).
  dh_discover_tests(train_tests unit ENVIRONMENT MALLOC_TOP_PAD_=1073741824)
  # `--target depth-hints` leaves the trainer out (read from make's dry run).
  if(CMAKE_GENERATOR MATCHES "Makefiles")
    add_test(NAME Build.TheToolBuildsWithoutTheTrainer
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tool_without_trainer_test.sh ${PROJECT_BINARY_DIR})
    set_tests_properties(Build.TheToolBuildsWithoutTheTrainer PROPERTIES LABELS unit TIMEOUT 120)
  endif()
endif()

# The include graph of lib/ and the CMake links that must match it (docs/testing.md).
add_test(NAME LibGraph.IncludesAndLinksFollowTheStageOrder
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lib_graph_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME LibGraph.TheCheckFailsOnEachKindOfViolation
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lib_graph_selftest.sh)
set_tests_properties(LibGraph.IncludesAndLinksFollowTheStageOrder
  LibGraph.TheCheckFailsOnEachKindOfViolation PROPERTIES LABELS unit TIMEOUT 60)

add_test(NAME Labels.EveryTestThatStartsAProgramHasItsLabel
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/labels_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
add_test(NAME Labels.TheCheckFailsOnAWrongLabelAndSkipsWhatIsNotBuilt
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/labels_selftest.sh)
set_tests_properties(Labels.EveryTestThatStartsAProgramHasItsLabel
  Labels.TheCheckFailsOnAWrongLabelAndSkipsWhatIsNotBuilt PROPERTIES LABELS unit TIMEOUT 60)
# No test binary built at all: the check has nothing to read.
set_tests_properties(Labels.EveryTestThatStartsAProgramHasItsLabel PROPERTIES SKIP_RETURN_CODE 77)

# The Python store reader, installed as a user would (`pip install ./pipelines/python`, offline,
# into a venv that sees Debian's numpy, h5py and torch); every reader test runs the venv's
# python, so it reads the installed package, not the source tree. The KITTI tests share one
# store of the shared frames and its .npy export, made once per run; they skip (77) without
# ../shared.
set(python_reader_dir ${CMAKE_CURRENT_BINARY_DIR}/python_reader)
set(python_reader_venv ${CMAKE_CURRENT_BINARY_DIR}/python_reader_venv)
add_test(NAME python_reader.install_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/install_reader_package.sh /usr/bin/python3
    ${PROJECT_SOURCE_DIR}/pipelines/python ${python_reader_venv})
set_tests_properties(python_reader.install_package PROPERTIES
  FIXTURES_SETUP python_reader_package TIMEOUT 300 LABELS system)
add_test(NAME python_reader.make_store
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/make_reader_store.sh $<TARGET_FILE:depth-hints>
    ${PROJECT_SOURCE_DIR}/../shared/data/kitti_raw
    ${PROJECT_SOURCE_DIR}/data_manifests/kitti_raw_reference_hints.txt ${python_reader_dir})
set_tests_properties(python_reader.make_store PROPERTIES
  FIXTURES_SETUP python_reader_store SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS system)
foreach(script reader_parity_test reader_dataloader_test reader_flip_campaign_test)
  add_test(NAME python_reader.${script}
    COMMAND ${python_reader_venv}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/python/${script}.py
      ${python_reader_dir})
  set_tests_properties(python_reader.${script} PROPERTIES
    FIXTURES_REQUIRED "python_reader_store;python_reader_package" SKIP_RETURN_CODE 77
    TIMEOUT 600 LABELS system)
endforeach()
# Stores made with h5py in the test itself: confidence, and the checks of the reader.
foreach(script reader_confidence_test reader_integrity_test)
  add_test(NAME python_reader.${script}
    COMMAND ${python_reader_venv}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/python/${script}.py)
  set_tests_properties(python_reader.${script} PROPERTIES
    FIXTURES_REQUIRED python_reader_package TIMEOUT 300 LABELS system)
endforeach()
# The speed script runs (one pass, so it is quick) and reports; its figures are not asserted.
add_test(NAME python_reader.benchmark_script
  COMMAND ${python_reader_venv}/bin/python ${PROJECT_SOURCE_DIR}/pipelines/python/benchmark_reader.py
    ${python_reader_dir}/kitti.h5 --max-images 4 --repeats 1 --json)
set_tests_properties(python_reader.benchmark_script PROPERTIES
  FIXTURES_REQUIRED "python_reader_store;python_reader_package" TIMEOUT 300 LABELS system
  PASS_REGULAR_EXPRESSION "\"images\": 4,.*\"ratio_to_bare_read\".*\"goal_met\": (true|false)")

option(DEPTH_HINTS_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(DEPTH_HINTS_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The baseline path on a CPU without AVX2, under qemu-user (label `system`; skips without qemu or
# ../shared): matcher equality on a bounded set of images, the fusion tests, and a two-image
# generate whose hints must equal the native run's.
add_test(NAME system.qemu_baseline
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/qemu_baseline.sh $<TARGET_FILE:depth-hints>
    $<TARGET_FILE:stereo_tests> $<TARGET_FILE:fusion_tests> ${PROJECT_SOURCE_DIR}/../shared
    ${CMAKE_CURRENT_BINARY_DIR}/qemu_baseline)
set_tests_properties(system.qemu_baseline PROPERTIES
  LABELS system SKIP_RETURN_CODE 77 TIMEOUT 1800)

# pipelines/kubernetes: the manifests' command lines run once per completion index on the
# synthetic sample; the merged store's hints must equal one run's.
add_test(NAME Kubernetes.IndexedJobAndMergeMakeTheHintsOfOneRun
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/kubernetes_jobs_test.sh $<TARGET_FILE:depth-hints>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/kubernetes_jobs)
set_tests_properties(Kubernetes.IndexedJobAndMergeMakeTheHintsOfOneRun PROPERTIES
  LABELS integration TIMEOUT 300)

# README.md and the user docs speak to users: no development sessions, machine load, dates or
# ../shared paths (tests/docs/speak_to_users_test.sh).
add_test(NAME Docs.SpeakToUsers
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/speak_to_users_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.SpeakToUsers PROPERTIES LABELS unit TIMEOUT 60)

# One version number: depth-hints --version and the Python package's pyproject.toml carry
# project()'s version (tests/packaging/one_version_test.sh).
add_test(NAME Packaging.OneVersion
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/packaging/one_version_test.sh $<TARGET_FILE:depth-hints>
    ${PROJECT_SOURCE_DIR})
set_tests_properties(Packaging.OneVersion PROPERTIES LABELS integration TIMEOUT 60)
