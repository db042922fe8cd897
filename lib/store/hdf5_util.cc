#include "store/hdf5_util.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <fstream>
#include <utility>

#include "store/hint_store.h"

namespace depth_hints::hdf5 {
namespace {

herr_t AppendErrorEntry(unsigned /*depth*/, const H5E_error2_t* entry, void* text) {
  auto* message = static_cast<std::string*>(text);
  if (!message->empty()) *message += "; ";
  *message += entry->func_name ? entry->func_name : "?";
  *message += "(): ";
  // Descriptions may embed ctime()'s line break; keep the message on one line.
  for (const char* c = entry->desc ? entry->desc : "(no description)"; *c != '\0'; ++c) {
    if (*c != '\n') *message += *c;
  }
  return 0;
}

// The current thread's HDF5 error stack as one line, outermost call first; clears it.
std::string TakeErrorStack() {
  std::string text;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, AppendErrorEntry, &text);
  H5Eclear2(H5E_DEFAULT);
  return text.empty() ? "no HDF5 error reported" : text;
}

Handle CreateAttribute(hid_t object, const char* name, hid_t file_type, hid_t space,
                       const std::string& path) {
  return Handle(H5Acreate2(object, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                path, fmt::format("cannot create attribute '{}'", name));
}

Handle ScalarSpace(const std::string& path) {
  return Handle(H5Screate(H5S_SCALAR), H5Sclose, path, "cannot create a dataspace");
}

Handle OpenAttribute(hid_t object, const char* name, const std::string& path) {
  return Handle(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, path,
                fmt::format("cannot open attribute '{}'", name));
}

template <typename T>
void WriteScalarAttribute(hid_t object, const char* name, T value, const std::string& path) {
  const Handle space = ScalarSpace(path);
  const Handle attribute = CreateAttribute(object, name, TypeOf<T>::File(), space.get(), path);
  Check(H5Awrite(attribute.get(), TypeOf<T>::Memory(), &value), path,
        fmt::format("cannot write attribute '{}'", name));
}

// Opens an attribute that must hold exactly one value.
Handle OpenSingleValueAttribute(hid_t object, const char* name, const std::string& path) {
  Handle attribute = OpenAttribute(object, name, path);
  const Handle space(H5Aget_space(attribute.get()), H5Sclose, path,
                     fmt::format("cannot read attribute '{}'", name));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) {
    throw StoreError(path, fmt::format("attribute '{}' is not a single value", name));
  }
  return attribute;
}

template <typename T>
T ReadScalarAttribute(hid_t object, const char* name, const std::string& path) {
  const Handle attribute = OpenSingleValueAttribute(object, name, path);
  T value{};
  Check(H5Aread(attribute.get(), TypeOf<T>::Memory(), &value), path,
        fmt::format("cannot read attribute '{}'", name));
  return value;
}

// Copies out and frees the strings HDF5 allocated for a variable-length string read.
std::vector<std::string> TakeStrings(std::vector<char*>& strings, hid_t type, hid_t space,
                                     const std::string& path) {
  std::vector<std::string> result;
  if (strings.empty()) return result;  // nothing to free (HDF5 refuses an empty reclaim)
  result.reserve(strings.size());
  for (const char* text : strings) result.emplace_back(text ? text : "");
  Check(H5Dvlen_reclaim(type, space, H5P_DEFAULT, strings.data()), path,
        "cannot free variable-length strings");
  return result;
}

// No HDF5 clean-up at exit: a file whose close failed (a full disk) stays open in the library,
// and closing it again at exit crashed HDF5 1.10 after the error had been reported. Every file
// the store writes is closed (or removed) by its owner; set before main, before any HDF5 call.
const bool kNoCleanUpAtExit = H5dont_atexit() >= 0;

}  // namespace

void DisableErrorPrinting() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

void Fail(const std::string& path, const std::string& what) {
  throw StoreError(path, what, TakeErrorStack());
}

void Check(herr_t status, const std::string& path, const std::string& what) {
  if (status < 0) Fail(path, what);
}

Handle::Handle(hid_t id, CloseFunction close, const std::string& path, const std::string& what)
    : id_(id), close_(close) {
  if (id < 0) Fail(path, what);
}

Handle::~Handle() { Close(); }

Handle::Handle(Handle&& other) noexcept
    : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    Close();
    id_ = std::exchange(other.id_, H5I_INVALID_HID);
    close_ = other.close_;
  }
  return *this;
}

herr_t Handle::Close() {
  if (id_ < 0) return 0;
  const herr_t status = close_(id_);
  id_ = H5I_INVALID_HID;
  return status;
}

Handle Utf8StringType(const std::string& path) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, path, "cannot create a string type");
  Check(H5Tset_size(type.get(), H5T_VARIABLE), path, "cannot create a string type");
  Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), path, "cannot create a string type");
  return type;
}

Handle FixedStringType(size_t length, const std::string& path) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, path, "cannot create a string type");
  Check(H5Tset_size(type.get(), length), path, "cannot create a string type");
  Check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), path, "cannot create a string type");
  Check(H5Tset_cset(type.get(), H5T_CSET_ASCII), path, "cannot create a string type");
  return type;
}

void WriteAttribute(hid_t object, const char* name, int32_t value, const std::string& path) {
  WriteScalarAttribute(object, name, value, path);
}

void WriteAttribute(hid_t object, const char* name, float value, const std::string& path) {
  WriteScalarAttribute(object, name, value, path);
}

void WriteAttribute(hid_t object, const char* name, const std::string& value,
                    const std::string& path) {
  const Handle type = Utf8StringType(path);
  const Handle space = ScalarSpace(path);
  const Handle attribute = CreateAttribute(object, name, type.get(), space.get(), path);
  const char* text = value.c_str();
  Check(H5Awrite(attribute.get(), type.get(), &text), path,
        fmt::format("cannot write attribute '{}'", name));
}

void WriteAttribute(hid_t object, const char* name, const std::vector<int32_t>& values,
                    const std::string& path) {
  const hsize_t size = values.size();
  const Handle space(H5Screate_simple(1, &size, nullptr), H5Sclose, path,
                     "cannot create a dataspace");
  const Handle attribute =
      CreateAttribute(object, name, TypeOf<int32_t>::File(), space.get(), path);
  Check(H5Awrite(attribute.get(), TypeOf<int32_t>::Memory(), values.data()), path,
        fmt::format("cannot write attribute '{}'", name));
}

bool HasAttribute(hid_t object, const char* name, const std::string& path) {
  const htri_t exists = H5Aexists(object, name);
  Check(exists, path, fmt::format("cannot look up attribute '{}'", name));
  return exists > 0;
}

int32_t ReadIntAttribute(hid_t object, const char* name, const std::string& path) {
  return ReadScalarAttribute<int32_t>(object, name, path);
}

float ReadFloatAttribute(hid_t object, const char* name, const std::string& path) {
  return ReadScalarAttribute<float>(object, name, path);
}

std::string ReadStringAttribute(hid_t object, const char* name, const std::string& path) {
  const Handle attribute = OpenSingleValueAttribute(object, name, path);
  const Handle type = Utf8StringType(path);
  const Handle space = ScalarSpace(path);
  std::vector<char*> text(1, nullptr);
  Check(H5Aread(attribute.get(), type.get(), text.data()), path,
        fmt::format("cannot read attribute '{}' as a variable-length string", name));
  return TakeStrings(text, type.get(), space.get(), path).front();
}

std::vector<int32_t> ReadIntArrayAttribute(hid_t object, const char* name,
                                           const std::string& path) {
  const Handle attribute = OpenAttribute(object, name, path);
  const Handle space(H5Aget_space(attribute.get()), H5Sclose, path,
                     fmt::format("cannot read attribute '{}'", name));
  const hssize_t size = H5Sget_simple_extent_npoints(space.get());
  if (size < 0) Fail(path, fmt::format("cannot read attribute '{}'", name));
  std::vector<int32_t> values(static_cast<size_t>(size));
  Check(H5Aread(attribute.get(), TypeOf<int32_t>::Memory(), values.data()), path,
        fmt::format("cannot read attribute '{}'", name));
  return values;
}

Handle CreateColumn(hid_t parent, const char* name, hid_t file_type, hsize_t rows,
                    const std::string& path) {
  const std::string what = fmt::format("cannot create dataset '{}'", name);
  const Handle space(H5Screate_simple(1, &rows, nullptr), H5Sclose, path,
                     "cannot create a dataspace");
  const Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, path, what);
  if (H5Tis_variable_str(file_type) == 0) {  // HDF5 filters no variable-length data
    const hsize_t chunk = std::clamp<hsize_t>(rows, 1, kColumnChunkRows);
    Check(H5Pset_chunk(properties.get(), 1, &chunk), path, what);
    Check(H5Pset_fletcher32(properties.get()), path, what);
  }
  return Handle(
      H5Dcreate2(parent, name, file_type, space.get(), H5P_DEFAULT, properties.get(), H5P_DEFAULT),
      H5Dclose, path, what);
}

Handle OpenDataset(hid_t parent, const char* name, const std::string& path) {
  // Only a dataset of this file: no link to another file (external or soft), no raw data kept
  // in other files (external storage, virtual datasets).
  H5L_info_t link{};
  if (H5Lget_info(parent, name, &link, H5P_DEFAULT) < 0) {
    Fail(path, fmt::format("not a hint store: cannot open dataset '{}'", name));
  }
  if (link.type != H5L_TYPE_HARD) {
    throw StoreError(path,
                     fmt::format("not a hint store: '{}' is {} link, not a dataset of the "
                                 "file itself",
                                 name, link.type == H5L_TYPE_SOFT ? "a soft" : "an external"));
  }
  Handle dataset(H5Dopen2(parent, name, H5P_DEFAULT), H5Dclose, path,
                 fmt::format("not a hint store: cannot open dataset '{}'", name));
  const Handle properties(H5Dget_create_plist(dataset.get()), H5Pclose, path,
                          fmt::format("cannot inspect dataset '{}'", name));
  if (H5Pget_external_count(properties.get()) != 0 ||
      H5Pget_layout(properties.get()) == H5D_VIRTUAL) {
    throw StoreError(
        path, fmt::format("not a hint store: dataset '{}' keeps its data in other files", name));
  }
  return dataset;
}

void CheckStorage(hid_t dataset, hsize_t elements, const std::string& path, const char* name) {
  const Handle type(H5Dget_type(dataset), H5Tclose, path,
                    fmt::format("cannot inspect dataset '{}'", name));
  const Handle properties(H5Dget_create_plist(dataset), H5Pclose, path,
                          fmt::format("cannot inspect dataset '{}'", name));
  const size_t element_size = H5Tget_size(type.get());
  const hsize_t stored = H5Dget_storage_size(dataset);
  // Deflate expands at most ~1032 times; a chunked dataset is allowed that much.
  constexpr hsize_t kMaxExpansion = 1100;
  const bool contiguous = H5Pget_layout(properties.get()) == H5D_CONTIGUOUS;
  const long double needed = static_cast<long double>(elements) * element_size;
  const long double can_hold = static_cast<long double>(stored) * (contiguous ? 1 : kMaxExpansion);
  if (needed > can_hold) {
    throw StoreError(
        path,
        fmt::format(
            "bad hint store: dataset '{}' declares {} entries ({:.0f} bytes), but the file holds "
            "only {} bytes of it",
            name, elements, static_cast<double>(needed), stored));
  }
}

std::string ChunkLayout(hid_t dataset, const std::string& path) {
  const std::string what = "cannot inspect how a dataset is stored";
  const Handle properties(H5Dget_create_plist(dataset), H5Pclose, path, what);
  if (H5Pget_layout(properties.get()) != H5D_CHUNKED) return "contiguous";
  const int rank = H5Pget_chunk(properties.get(), 0, nullptr);
  if (rank < 0) Fail(path, what);
  std::vector<hsize_t> chunk(static_cast<size_t>(rank));
  if (H5Pget_chunk(properties.get(), rank, chunk.data()) < 0) Fail(path, what);
  std::string layout = fmt::format("chunk {}", fmt::join(chunk, "x"));
  const int filters = H5Pget_nfilters(properties.get());
  if (filters < 0) Fail(path, what);
  for (int k = 0; k < filters; ++k) {
    unsigned flags = 0, config = 0;
    size_t count = 16;
    std::vector<unsigned> parameters(count);
    const H5Z_filter_t id = H5Pget_filter2(properties.get(), static_cast<unsigned>(k), &flags,
                                           &count, parameters.data(), 0, nullptr, &config);
    if (id < 0) Fail(path, what);
    parameters.resize(std::min<size_t>(count, parameters.size()));
    layout += fmt::format("; filter {} flags {} ({})", id, flags, fmt::join(parameters, " "));
  }
  return layout;
}

std::string ContiguousBytes(hid_t dataset, const std::string& path) {
  const haddr_t offset = H5Dget_offset(dataset);
  const hsize_t size = H5Dget_storage_size(dataset);
  if (offset == HADDR_UNDEF) {
    H5Eclear2(H5E_DEFAULT);
    throw StoreError(path, "a variable-length string column is not stored contiguously");
  }
  std::ifstream file(path, std::ios::binary);
  std::string bytes(size, '\0');
  file.seekg(static_cast<std::streamoff>(offset));
  file.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!file) throw StoreError(path, "cannot read the stored bytes of an index column");
  return bytes;
}

bool HasChunk(hid_t dataset, hsize_t row) {
  const hsize_t offset[3] = {row, 0, 0};
  unsigned filter_mask = 0;
  haddr_t address = HADDR_UNDEF;
  hsize_t bytes = 0;
  if (H5Dget_chunk_info_by_coord(dataset, offset, &filter_mask, &address, &bytes) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  return address != HADDR_UNDEF && bytes > 0;
}

std::vector<hsize_t> DatasetShape(hid_t dataset, const std::string& path) {
  const Handle space(H5Dget_space(dataset), H5Sclose, path, "cannot read a dataset's shape");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) Fail(path, "cannot read a dataset's shape");
  std::vector<hsize_t> shape(static_cast<size_t>(rank));
  Check(H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr), path,
        "cannot read a dataset's shape");
  return shape;
}

void WriteColumnRows(hid_t dataset, hid_t memory_type, hsize_t first, hsize_t count,
                     const void* data, const std::string& path) {
  const Handle file_space(H5Dget_space(dataset), H5Sclose, path, "cannot select index rows");
  Check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &first, nullptr, &count, nullptr),
        path, "cannot select index rows");
  const Handle memory_space(H5Screate_simple(1, &count, nullptr), H5Sclose, path,
                            "cannot create a dataspace");
  // HDF5 allocates and zeroes its conversion buffers (1 MB each by default) on every write that
  // converts, as variable-length strings do; size them for the rows written instead.
  const Handle transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose, path, "cannot write index rows");
  const size_t buffer_bytes = std::clamp<size_t>(count, 1, 1 << 16) * sizeof(hvl_t);
  Check(H5Pset_buffer(transfer.get(), buffer_bytes, nullptr, nullptr), path,
        "cannot write index rows");
  Check(H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), transfer.get(), data),
        path, fmt::format("cannot write index rows {}..{}", first, first + count - 1));
}

void ReadImageRow(hid_t dataset, hid_t memory_type, hsize_t row, hsize_t height, hsize_t width,
                  void* data, const std::string& path, const std::string& what) {
  const hsize_t start[3] = {row, 0, 0};
  const hsize_t count[3] = {1, height, width};
  const Handle file_space(H5Dget_space(dataset), H5Sclose, path, what);
  Check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), path,
        what);
  const Handle memory_space(H5Screate_simple(3, count, nullptr), H5Sclose, path, what);
  Check(H5Dread(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data),
        path, what);
}

void ReadColumn(hid_t dataset, hid_t memory_type, void* data, const std::string& path) {
  Check(H5Dread(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), path,
        "cannot read the index");
}

std::vector<std::string> ReadStringColumn(hid_t dataset, const std::string& path) {
  const Handle type = Utf8StringType(path);
  const Handle space(H5Dget_space(dataset), H5Sclose, path, "cannot read the index");
  const hssize_t size = H5Sget_simple_extent_npoints(space.get());
  if (size < 0) Fail(path, "cannot read the index");
  std::vector<char*> strings(static_cast<size_t>(size), nullptr);
  Check(H5Dread(dataset, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, strings.data()), path,
        "cannot read the index as variable-length strings");
  return TakeStrings(strings, type.get(), space.get(), path);
}

}  // namespace depth_hints::hdf5
