// How a store's hint chunks are compressed (the root attribute `codec`), and its names. Plain
// values and pure functions: safe from any thread.
#pragma once

#include <optional>
#include <string>

#include "util/closed_set.h"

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

// The registry (util/closed_set.h): "deflate", "szip".
template <>
inline const Registry<StoreCodec>& RegistryOf<StoreCodec>() {
  static const Registry<StoreCodec> registry = MakeRegistry<StoreCodec>([](StoreCodec codec) {
    switch (codec) {
      case StoreCodec::kDeflate:
        return NamedValue<StoreCodec>{codec, "deflate", "shuffle + deflate, read by every h5py"};
      case StoreCodec::kSzip:
        return NamedValue<StoreCodec>{codec, "szip",
                                      "smaller and faster to read, needs an HDF5 with SZIP"};
    }
    return NamedValue<StoreCodec>{};
  });
  return registry;
}

}  // namespace depth_hints
