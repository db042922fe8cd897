// Speed of the store's codecs on real hints (docs/store-format.md): for each store named in
// DEPTH_HINTS_BENCH_STORES (paths separated by ':'), ReadHint (disparity, setting and any
// confidence) and ReadDepth (what a trainer reads) of each done row in turn, and EncodeHint
// (what generate spends per image, per deflate level) of its first done row. Without the
// variable there is nothing to run.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "store/hint_encoding.h"
#include "store/hint_store_reader.h"
#include "store/store_attributes.h"

namespace depth_hints {
namespace {

template <typename Read>
void ReadRows(benchmark::State& state, const std::string& path, const Read& read) {
  const HintStoreReader store(path);
  std::vector<size_t> rows;
  for (size_t row = 0; row < store.size(); ++row) {
    if (store.record(row).status == ImageStatus::kDone) rows.push_back(row);
  }
  if (rows.empty()) {
    state.SkipWithError(("no done row in " + path).c_str());
    return;
  }
  size_t next = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(read(store, rows[next]));
    next = (next + 1) % rows.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(NameOf(store.attributes().codec));
}

int RegisterStores() {
  const char* stores = std::getenv("DEPTH_HINTS_BENCH_STORES");
  if (stores == nullptr) return 0;
  std::istringstream list(stores);
  std::string path;
  int count = 0;
  while (std::getline(list, path, ':')) {
    if (path.empty()) continue;
    benchmark::RegisterBenchmark(("ReadHint/" + path).c_str(), [path](benchmark::State& state) {
      ReadRows(state, path, [](const HintStoreReader& store, size_t row) {
        return store.ReadHint(row).disparity.data;
      });
    })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("ReadDepth/" + path).c_str(), [path](benchmark::State& state) {
      ReadRows(state, path,
               [](const HintStoreReader& store, size_t row) { return store.ReadDepth(row).data; });
    })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(
        ("EncodeHint/" + path).c_str(),
        [path](benchmark::State& state) {
          const HintStoreReader store(path);
          FusedHint hint;
          for (size_t row = 0; row < store.size() && hint.disparity.empty(); ++row) {
            if (store.record(row).status == ImageStatus::kDone) hint = store.ReadHint(row);
          }
          if (hint.disparity.empty()) {
            state.SkipWithError(("no done row in " + path).c_str());
            return;
          }
          const int level = static_cast<int>(state.range(0));
          size_t bytes = 0;
          for (auto _ : state) {
            const EncodedHint encoded = EncodeHint(hint, level, store.attributes().codec);
            bytes = encoded.disparity_chunk.size() + encoded.setting_chunk.size() +
                    encoded.confidence_chunk.size();
          }
          state.SetItemsProcessed(state.iterations());
          state.counters["bytes"] = static_cast<double>(bytes);
        })
        ->ArgName("level")
        ->DenseRange(1, 6)
        ->Unit(benchmark::kMillisecond);
    ++count;
  }
  return count;
}

const int registered = RegisterStores();

}  // namespace
}  // namespace depth_hints
