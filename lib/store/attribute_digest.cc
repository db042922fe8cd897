#include "store/attribute_digest.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "dataset/split_list.h"
#include "store/hdf5_util.h"
#include "store/hint_store.h"

namespace depth_hints {
namespace {

herr_t CollectName(hid_t /*object*/, const char* name, const H5A_info_t* /*info*/, void* names) {
  static_cast<std::vector<std::string>*>(names)->emplace_back(name);
  return 0;
}

// One attribute in canonical form (see CanonicalAttributes).
std::string CanonicalAttribute(hid_t object, const std::string& name, const std::string& path) {
  const std::string what = fmt::format("cannot read attribute '{}'", name);
  const hdf5::Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, path, what);
  const hdf5::Handle type(H5Aget_type(attribute.get()), H5Tclose, path, what);
  const hdf5::Handle space(H5Aget_space(attribute.get()), H5Sclose, path, what);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) hdf5::Fail(path, what);
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  hdf5::Check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), path, what);
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) hdf5::Fail(path, what);

  const H5T_class_t type_class = H5Tget_class(type.get());
  std::string tag, value;
  if (type_class == H5T_STRING && H5Tis_variable_str(type.get()) > 0 && rank == 0) {
    tag = "str";
    value = hdf5::ReadStringAttribute(object, name.c_str(), path);
  } else if (type_class == H5T_INTEGER || type_class == H5T_FLOAT) {
    const size_t size = H5Tget_size(type.get());
    const bool is_signed = type_class == H5T_FLOAT || H5Tget_sign(type.get()) == H5T_SGN_2;
    tag = fmt::format("{}{}", type_class == H5T_FLOAT ? 'f' : (is_signed ? 'i' : 'u'), size);
    const hdf5::Handle little_endian(H5Tcopy(type.get()), H5Tclose, path, what);
    hdf5::Check(H5Tset_order(little_endian.get(), H5T_ORDER_LE), path, what);
    value.resize(static_cast<size_t>(count) * size);
    hdf5::Check(H5Aread(attribute.get(), little_endian.get(), value.data()), path, what);
  } else {
    throw StoreError(path, fmt::format("bad hint store: attribute '{}' has a type hint stores do "
                                       "not use (only numbers and a variable-length string)",
                                       name));
  }
  std::string canonical = name;
  canonical += '\0';
  canonical += tag;
  canonical += '\0';
  canonical += fmt::format("{}", fmt::join(dims, ","));
  canonical += '\0';
  canonical += std::to_string(value.size());
  canonical += '\0';
  canonical += value;
  return canonical;
}

}  // namespace

std::string CanonicalAttributes(hid_t object, const std::string& path) {
  std::vector<std::string> names;
  hsize_t position = 0;
  hdf5::Check(H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_NATIVE, &position, CollectName, &names),
              path, "cannot list the root attributes");
  std::sort(names.begin(), names.end());
  std::string canonical;
  for (const std::string& name : names) {
    if (name != kAttributesDigestName) canonical += CanonicalAttribute(object, name, path);
  }
  return canonical;
}

void WriteAttributesDigest(hid_t object, const std::string& path) {
  hdf5::WriteAttribute(object, kAttributesDigestName, Sha256Hex(CanonicalAttributes(object, path)),
                       path);
}

void CheckAttributesDigest(hid_t object, bool required, const std::string& path) {
  if (!hdf5::HasAttribute(object, kAttributesDigestName, path)) {
    if (!required) return;
    throw StoreError(path, fmt::format("damaged store: its root attribute '{}' is missing (every "
                                       "store of this schema has it)",
                                       kAttributesDigestName));
  }
  const std::string stored = hdf5::ReadStringAttribute(object, kAttributesDigestName, path);
  const std::string computed = Sha256Hex(CanonicalAttributes(object, path));
  if (stored != computed) {
    throw StoreError(path, fmt::format("damaged store: its root attributes do not match their "
                                       "SHA-256 '{}' (an attribute was changed, added or removed "
                                       "since the store was written)",
                                       kAttributesDigestName));
  }
}

}  // namespace depth_hints
