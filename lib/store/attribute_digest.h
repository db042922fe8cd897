// The digest that seals a store's root attributes (schema 4): attribute `attributes_sha256`, the
// hex SHA-256 of the canonical bytes of every other root attribute (docs/store-format.md,
// "Integrity"), so that a changed, added or removed attribute is found on open.
#pragma once

#include <hdf5.h>

#include <string>

namespace depth_hints {

constexpr char kAttributesDigestName[] = "attributes_sha256";

// The canonical bytes of every root attribute of `object` but the digest, in byte order of their
// names: per attribute, name NUL tag NUL dims NUL length NUL value, with tag i<n>/u<n>/f<n> (n
// bytes, value little-endian) or "str" (a scalar variable-length string, value its UTF-8 bytes),
// dims the comma-separated extent ("" for a scalar) and length the value's byte count in
// decimal. Throws StoreError for an attribute of any other type.
std::string CanonicalAttributes(hid_t object, const std::string& path);

// Writes attributes_sha256 over the attributes `object` has now; call after the last of them.
void WriteAttributesDigest(hid_t object, const std::string& path);

// Throws StoreError "damaged store: ..." unless attributes_sha256 matches the other attributes;
// with `required` (schema 4 and later) also when it is missing. Without it and not required
// (stores before schema 4) nothing is checked.
void CheckAttributesDigest(hid_t object, bool required, const std::string& path);

}  // namespace depth_hints
