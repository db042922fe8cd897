// Internal to the store: owned HDF5 ids, failures that carry the HDF5 error stack, and the typed
// attribute and 1-D column I/O the store layout is built from. Every function takes the path of
// the file it works on, so that a StoreError names it.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace depth_hints::hdf5 {

// Stops HDF5 from printing its error stack to stderr; the store reports it in StoreError.
void DisableErrorPrinting();

// Throws StoreError "<path>: <what>: <HDF5 error stack, outermost call first>" and clears the
// stack.
[[noreturn]] void Fail(const std::string& path, const std::string& what);
// Fails as above when `status` is negative.
void Check(herr_t status, const std::string& path, const std::string& what);

// An HDF5 id closed with its own close function when it goes out of scope.
class Handle {
 public:
  using CloseFunction = herr_t (*)(hid_t);
  Handle() = default;
  // Takes ownership of `id`; fails (see Fail) when it is negative.
  Handle(hid_t id, CloseFunction close, const std::string& path, const std::string& what);
  ~Handle();
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  // Closes now and returns the close function's status (0 when nothing is open).
  herr_t Close();

 private:
  hid_t id_ = H5I_INVALID_HID;
  CloseFunction close_ = nullptr;
};

// Variable-length UTF-8 string, as h5py reads into str.
Handle Utf8StringType(const std::string& path);
// Fixed-length, null-padded ASCII string of `length` bytes (numpy 'S<length>').
Handle FixedStringType(size_t length, const std::string& path);

// File (explicitly little-endian) and memory types of the numeric element types the store uses.
template <typename T>
struct TypeOf;
template <>
struct TypeOf<int8_t> {
  static hid_t File() { return H5T_STD_I8LE; }
  static hid_t Memory() { return H5T_NATIVE_INT8; }
};
template <>
struct TypeOf<uint8_t> {
  static hid_t File() { return H5T_STD_U8LE; }
  static hid_t Memory() { return H5T_NATIVE_UINT8; }
};
template <>
struct TypeOf<int16_t> {
  static hid_t File() { return H5T_STD_I16LE; }
  static hid_t Memory() { return H5T_NATIVE_INT16; }
};
template <>
struct TypeOf<int32_t> {
  static hid_t File() { return H5T_STD_I32LE; }
  static hid_t Memory() { return H5T_NATIVE_INT32; }
};
template <>
struct TypeOf<float> {
  static hid_t File() { return H5T_IEEE_F32LE; }
  static hid_t Memory() { return H5T_NATIVE_FLOAT; }
};

// Scalar attributes; strings are variable-length UTF-8, arrays one-dimensional.
void WriteAttribute(hid_t object, const char* name, int32_t value, const std::string& path);
void WriteAttribute(hid_t object, const char* name, float value, const std::string& path);
void WriteAttribute(hid_t object, const char* name, const std::string& value,
                    const std::string& path);
void WriteAttribute(hid_t object, const char* name, const std::vector<int32_t>& values,
                    const std::string& path);

bool HasAttribute(hid_t object, const char* name, const std::string& path);
// Reads an attribute, converting it to the requested type; fails when it is missing or does not
// convert (for strings: when it is not a variable-length string).
int32_t ReadIntAttribute(hid_t object, const char* name, const std::string& path);
float ReadFloatAttribute(hid_t object, const char* name, const std::string& path);
std::string ReadStringAttribute(hid_t object, const char* name, const std::string& path);
std::vector<int32_t> ReadIntArrayAttribute(hid_t object, const char* name, const std::string& path);

// Rows per chunk of an index column.
constexpr hsize_t kColumnChunkRows = 16384;
// Creates a one-dimensional dataset of `rows` elements of `file_type`: in chunks of
// kColumnChunkRows rows, each with HDF5's Fletcher-32 checksum; variable-length strings, which
// HDF5 does not filter, contiguous (their digest: store_schema::IndexTextDigest).
Handle CreateColumn(hid_t parent, const char* name, hid_t file_type, hsize_t rows,
                    const std::string& path);
// Opens a dataset that is a hard link of the file holding its own data: fails on an external or
// soft link, external storage or a virtual dataset (whose data would come from another file).
Handle OpenDataset(hid_t parent, const char* name, const std::string& path);
// Fails unless the file holds the storage `elements` elements of the dataset need (contiguous:
// all of it; chunked: enough for deflate's largest expansion), so that nothing is allocated for
// a size the file cannot back.
void CheckStorage(hid_t dataset, hsize_t elements, const std::string& path, const char* name);
// How a chunked dataset stores its data, as text: the chunk shape, then each filter of its
// pipeline with its flags and parameters, in order (a contiguous dataset: "contiguous"). Two
// datasets of one element type with equal layouts store an image in the same bytes.
std::string ChunkLayout(hid_t dataset, const std::string& path);
// The bytes a contiguous dataset keeps in the file at `path`, read from the file itself (not
// through HDF5); fails for a dataset that is not stored contiguously.
std::string ContiguousBytes(hid_t dataset, const std::string& path);
// Whether the chunk holding row `row` of a chunked [N,H,W] dataset is stored.
bool HasChunk(hid_t dataset, hsize_t row);
// The dimensions of a dataset.
std::vector<hsize_t> DatasetShape(hid_t dataset, const std::string& path);
// Writes `count` elements of `memory_type` from `data` to rows [first, first + count) of a
// one-dimensional dataset.
void WriteColumnRows(hid_t dataset, hid_t memory_type, hsize_t first, hsize_t count,
                     const void* data, const std::string& path);
// Reads image `row` of a [N,H,W] dataset through its filters (a corrupt chunk fails here): H x W
// elements of `memory_type` into `data`; fails with `what`.
void ReadImageRow(hid_t dataset, hid_t memory_type, hsize_t row, hsize_t height, hsize_t width,
                  void* data, const std::string& path, const std::string& what);
// Reads a whole one-dimensional dataset as `memory_type` into `data`.
void ReadColumn(hid_t dataset, hid_t memory_type, void* data, const std::string& path);
// Reads a whole one-dimensional variable-length string dataset.
std::vector<std::string> ReadStringColumn(hid_t dataset, const std::string& path);

}  // namespace depth_hints::hdf5
