# libaec's szlib interface encodes the SZIP chunks (--codec szip); HDF5 decodes them.
find_library(SZIP_LIBRARY NAMES sz REQUIRED)
find_path(SZIP_INCLUDE_DIR szlib.h REQUIRED)

add_library(dh_store STATIC
  attribute_digest.cc
  hdf5_util.cc
  hint_export.cc
  hint_consistency.cc
  hint_encoding.cc
  hint_journal.cc
  hint_store_reader.cc
  hint_store_writer.cc
  npy_export.cc
  png16_export.cc
  split_comparison.cc
  store_identity.cc
  store_merge.cc
  store_open.cc
  store_schema.cc
  store_verify.cc
)
target_include_directories(dh_store PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_include_directories(dh_store PRIVATE ${SZIP_INCLUDE_DIR})
target_link_libraries(dh_store PUBLIC dh_fusion dh_stereo dh_image dh_dataset dh_util ${OpenCV_LIBS}
  PRIVATE hdf5::hdf5 ZLIB::ZLIB ${SZIP_LIBRARY} nlohmann_json::nlohmann_json)
target_link_libraries(dh_store PRIVATE dh_warnings)
