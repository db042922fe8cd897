# Install rules and the Debian package (docs/install.md). Two components: depth-hints (the
# tool, the Python store reader's source, the Slurm scripts and the Kubernetes Jobs) and, with the trainer,
# depth-hints-train (the LibTorch binary, which depth-hints runs from beside itself). Each has
# its man page (help2man, at build time) and the DEP-5 copyright file cmake/copyright.
include(GNUInstallDirs)

find_program(HELP2MAN_EXECUTABLE help2man)
find_program(GZIP_EXECUTABLE gzip)
if(NOT HELP2MAN_EXECUTABLE OR NOT GZIP_EXECUTABLE)
  message(WARNING "help2man or gzip not found (Debian: help2man): no man pages are made")
endif()

# Installs the copyright file and, with help2man, the gzipped man page of binary `target`, made
# from its --help and --version, into `component`; `summary` is the page's NAME line.
function(depth_hints_package_docs target component summary)
  install(FILES ${PROJECT_SOURCE_DIR}/cmake/copyright
    DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/${component} COMPONENT ${component})
  if(NOT HELP2MAN_EXECUTABLE OR NOT GZIP_EXECUTABLE)
    return()
  endif()
  set(page ${PROJECT_BINARY_DIR}/man/${target}.1)
  # Run as a bare name found on PATH, so that the page shows `depth-hints`, not a build path.
  add_custom_command(OUTPUT ${page}.gz
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
    COMMAND ${CMAKE_COMMAND} -E env "PATH=$<TARGET_FILE_DIR:${target}>:$ENV{PATH}"
      ${HELP2MAN_EXECUTABLE} --no-info --section=1 --name=${summary}
      --include=${PROJECT_SOURCE_DIR}/cmake/man-page.h2m --output=${page} ${target}
    COMMAND ${GZIP_EXECUTABLE} -9nf ${page}
    DEPENDS ${target} ${PROJECT_SOURCE_DIR}/cmake/man-page.h2m VERBATIM)
  add_custom_target(${target}-man-page ALL DEPENDS ${page}.gz)
  install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT ${component})
endfunction()

depth_hints_package_docs(depth-hints depth-hints
  "make, check, shard, merge, inspect and evaluate Depth Hints of stereo corpora in HDF5")
if(DEPTH_HINTS_BUILD_TRAINER)
  depth_hints_package_docs(depth-hints-train depth-hints-train
    "train and run a monocular depth network on Depth Hints")
endif()

install(TARGETS depth-hints RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT depth-hints)
if(DEPTH_HINTS_BUILD_TRAINER)
  install(TARGETS depth-hints-train RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    COMPONENT depth-hints-train)
endif()
set(depth_hints_share ${CMAKE_INSTALL_DATADIR}/depth-hints)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/pipelines/python/ DESTINATION ${depth_hints_share}/python
  COMPONENT depth-hints
  PATTERN __pycache__ EXCLUDE PATTERN *.egg-info EXCLUDE PATTERN build EXCLUDE)
foreach(scheduler slurm kubernetes)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/pipelines/${scheduler}/
    DESTINATION ${depth_hints_share}/${scheduler} COMPONENT depth-hints USE_SOURCE_PERMISSIONS)
endforeach()

set(CPACK_PACKAGE_NAME depth-hints)
set(CPACK_PACKAGE_VENDOR "depth-hints")
set(CPACK_PACKAGE_CONTACT "depth-hints maintainers <depth-hints@localhost>")
set(CPACK_PACKAGE_INSTALL_DIRECTORY depth-hints)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL depth-hints)
if(DEPTH_HINTS_BUILD_TRAINER)
  list(APPEND CPACK_COMPONENTS_ALL depth-hints-train)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Runtime dependencies from the binaries' shared libraries (dpkg-shlibdeps: libopencv-*406,
# libtbb12, libhdf5-103-1, libfmt9, libssl3, libtorch1.13, ...), not a hand-kept list.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_DEPTH-HINTS_PACKAGE_NAME depth-hints)
# Each description's first line is the package's summary; no CPACK_PACKAGE_DESCRIPTION_SUMMARY,
# which CPack would put above every description as a second, repeated summary.
set(CPACK_DEBIAN_DEPTH-HINTS_DESCRIPTION
  "Fused-SGM Depth Hints for KITTI-style stereo corpora, stored in HDF5
depth-hints turns rectified stereo pairs (KITTI raw, KITTI 2015, Middlebury 2014 or a CSV
manifest) into the Depth Hints of Watson et al. (ICCV 2019) in one HDF5 store, and checks,
shards, merges, inspects and evaluates such stores. The Python store reader's source is in
/usr/share/depth-hints/python, the Slurm scripts and Kubernetes Jobs in
/usr/share/depth-hints/slurm and /usr/share/depth-hints/kubernetes.")
set(CPACK_DEBIAN_DEPTH-HINTS_PACKAGE_SUGGESTS "python3-h5py, python3-numpy, slurm-client")
set(CPACK_DEBIAN_DEPTH-HINTS-TRAIN_PACKAGE_NAME depth-hints-train)
set(CPACK_DEBIAN_DEPTH-HINTS-TRAIN_DESCRIPTION
  "LibTorch trainer of depth-hints (train, predict, evaluate --checkpoint)
A monodepth2-style depth network trained with the Depth Hints loss on depth-hints stores;
depth-hints hands its train, predict and evaluate --checkpoint commands to this binary.")
set(CPACK_DEBIAN_DEPTH-HINTS-TRAIN_PACKAGE_DEPENDS "depth-hints (= ${PROJECT_VERSION})")
include(CPack)
