// How a store's hint chunks are compressed (the root attribute `codec`), and its names. Plain
// values and pure functions: safe from any thread.
#pragma once

#include <optional>
#include <string>

namespace depth_hints {

// How the hint chunks are compressed, root attribute `codec`. Readers need not care: HDF5
// decodes both with its built-in filters.
enum class StoreCodec {
  kDeflate,  // every dataset shuffle + deflate: read by every HDF5 and h5py build
  // /hints/disparity with HDF5's SZIP filter (libaec; nearest-neighbour coding, 8 pixels per
  // block); the uint8 maps shuffle + deflate, which compresses them better. Needs an HDF5 built
  // with SZIP to read.
  kSzip,
};

inline const char* StoreCodecName(StoreCodec codec) {
  return codec == StoreCodec::kSzip ? "szip" : "deflate";
}
inline std::optional<StoreCodec> ParseStoreCodec(const std::string& name) {
  if (name == "deflate") return StoreCodec::kDeflate;
  if (name == "szip") return StoreCodec::kSzip;
  return std::nullopt;
}

}  // namespace depth_hints
