// Damage for the store tests, done through HDF5's C API: single bits flipped in the bytes a
// dataset stores (its chunks or its contiguous data) or in an attribute's value, and datasets or
// groups replaced by other types, layouts or links.
#pragma once

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace depth_hints::testing {

// Where a dataset keeps bytes in the file: [offset, offset + size).
struct StoredBytes {
  uint64_t offset = 0;
  uint64_t size = 0;
};

// The stored chunks of a chunked dataset, or its contiguous data, of `dataset_path` in `path`.
inline std::vector<StoredBytes> StoredBytesOf(const std::string& path,
                                              const std::string& dataset_path) {
  std::vector<StoredBytes> stored;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t dataset = H5Dopen2(file, dataset_path.c_str(), H5P_DEFAULT);
  const hid_t properties = H5Dget_create_plist(dataset);
  if (H5Pget_layout(properties) == H5D_CHUNKED) {
    const hid_t space = H5Dget_space(dataset);
    hsize_t chunks = 0;
    H5Dget_num_chunks(dataset, space, &chunks);
    for (hsize_t k = 0; k < chunks; ++k) {
      hsize_t offset[3] = {0, 0, 0}, size = 0;
      unsigned mask = 0;
      haddr_t address = HADDR_UNDEF;
      H5Dget_chunk_info(dataset, space, k, offset, &mask, &address, &size);
      stored.push_back({address, size});
    }
    H5Sclose(space);
  } else {
    stored.push_back({H5Dget_offset(dataset), H5Dget_storage_size(dataset)});
  }
  H5Pclose(properties);
  H5Dclose(dataset);
  H5Fclose(file);
  return stored;
}

// Flips bit `bit` (0..7) of the byte at `offset` of the file (twice restores it).
inline void FlipFileBit(const std::string& path, uint64_t offset, int bit) {
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekg(static_cast<std::streamoff>(offset));
  char byte = 0;
  file.read(&byte, 1);
  byte = static_cast<char>(byte ^ (1 << bit));
  file.seekp(static_cast<std::streamoff>(offset));
  file.write(&byte, 1);
  ASSERT_TRUE(file.good()) << path << " at " << offset;
}

// The value bytes of a root attribute as stored (a variable-length string: its text).
inline std::string AttributeBytes(hid_t file, const std::string& name) {
  const hid_t attribute = H5Aopen(file, name.c_str(), H5P_DEFAULT);
  const hid_t type = H5Aget_type(attribute);
  std::string bytes;
  if (H5Tis_variable_str(type) > 0) {
    char* text = nullptr;
    H5Aread(attribute, type, &text);
    bytes = text;
    H5free_memory(text);
  } else {
    const hid_t space = H5Aget_space(attribute);
    bytes.resize(H5Tget_size(type) * static_cast<size_t>(H5Sget_simple_extent_npoints(space)));
    H5Aread(attribute, type, bytes.data());
    H5Sclose(space);
  }
  H5Tclose(type);
  H5Aclose(attribute);
  return bytes;
}

inline void WriteAttributeBytes(hid_t file, const std::string& name, const std::string& bytes) {
  const hid_t attribute = H5Aopen(file, name.c_str(), H5P_DEFAULT);
  const hid_t type = H5Aget_type(attribute);
  if (H5Tis_variable_str(type) > 0) {
    const char* text = bytes.c_str();
    H5Awrite(attribute, type, &text);
  } else {
    H5Awrite(attribute, type, bytes.data());
  }
  H5Tclose(type);
  H5Aclose(attribute);
}

// The names of the root attributes.
inline std::vector<std::string> RootAttributeNames(const std::string& path) {
  std::vector<std::string> names;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hsize_t position = 0;
  H5Aiterate2(
      file, H5_INDEX_NAME, H5_ITER_INC, &position,
      [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(name);
        return 0;
      },
      &names);
  H5Fclose(file);
  return names;
}

// Flips bit `bit` of the value of root attribute `name` (of a string: of its text, which then
// must stay non-empty), rewriting it through HDF5. Returns the value's size in bits.
inline size_t FlipAttributeBit(const std::string& path, const std::string& name, size_t bit) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  std::string bytes = AttributeBytes(file, name);
  bytes[bit / 8] = static_cast<char>(bytes[bit / 8] ^ (1 << (bit % 8)));
  WriteAttributeBytes(file, name, bytes);
  H5Fclose(file);
  return bytes.size() * 8;
}

// Sets a float32 root attribute.
inline void SetFloatAttribute(const std::string& path, const std::string& name, float value) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t attribute = H5Aopen(file, name.c_str(), H5P_DEFAULT);
  H5Awrite(attribute, H5T_NATIVE_FLOAT, &value);
  H5Aclose(attribute);
  H5Fclose(file);
}

// Makes the store at `path` one of schema 3 without the attribute digest, as stores were before.
inline void MakeUnsealedSchema3(const std::string& path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Adelete(file, "attributes_sha256");
  const int32_t version = 3;
  const hid_t attribute = H5Aopen(file, "schema_version", H5P_DEFAULT);
  H5Awrite(attribute, H5T_NATIVE_INT32, &version);
  H5Aclose(attribute);
  H5Fclose(file);
}

// Replaces dataset `dataset_path` by one of `file_type` with the same shape and chunks (shuffle +
// deflate `level`, or none for a 1-D column), holding the old values converted by HDF5.
inline void ReplaceDataset(const std::string& path, const std::string& dataset_path,
                           hid_t file_type, hid_t memory_type, size_t element_size,
                           bool shuffle = true, int level = 6) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t old = H5Dopen2(file, dataset_path.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(old);
  const hid_t old_properties = H5Dget_create_plist(old);
  std::vector<char> values(element_size * static_cast<size_t>(H5Sget_simple_extent_npoints(space)));
  H5Dread(old, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> chunk(static_cast<size_t>(rank), 1);
  const bool chunked = H5Pget_layout(old_properties) == H5D_CHUNKED;
  if (chunked) H5Pget_chunk(old_properties, rank, chunk.data());
  H5Pclose(old_properties);
  H5Dclose(old);
  H5Ldelete(file, dataset_path.c_str(), H5P_DEFAULT);
  const hid_t properties = H5Pcreate(H5P_DATASET_CREATE);
  if (chunked) {
    H5Pset_chunk(properties, rank, chunk.data());
    if (shuffle) H5Pset_shuffle(properties);
    if (level >= 0) H5Pset_deflate(properties, static_cast<unsigned>(level));
  }
  const hid_t created = H5Dcreate2(file, dataset_path.c_str(), file_type, space, H5P_DEFAULT,
                                   properties, H5P_DEFAULT);
  H5Dwrite(created, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(created);
  H5Pclose(properties);
  H5Sclose(space);
  H5Fclose(file);
}

}  // namespace depth_hints::testing
