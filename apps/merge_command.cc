#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.h"
#include "pipeline/shard.h"
#include "store/hint_journal.h"
#include "store/store_merge.h"

namespace depth_hints::cli {
namespace {

namespace fs = std::filesystem;

struct MergeArgs {
  std::string out_path;
  std::vector<std::string> shard_paths;
  std::string codec;  // empty: the shards'
  std::optional<int> deflate_level;
  bool overwrite = false;
};

// The shard stores of --out on disk, checked to be all N of one count; a missing one is named
// with its path, and with its journal's progress when it was started but not finished.
std::vector<std::string> DiscoverShards(const std::string& out_path) {
  const std::vector<std::string> found = FindShardStores(out_path);
  if (found.empty()) {
    const fs::path out(out_path);
    throw StoreError(fmt::format("no shard stores of {} found: looked for {}.shard-K-of-N{} in {}",
                                 out_path, out.stem().string(), out.extension().string(),
                                 out.parent_path().empty() ? "." : out.parent_path().string()));
  }
  // The count is in every name; take it from the first and check all of them.
  const std::string name = fs::path(found.front()).filename().string();
  const size_t of = name.rfind("-of-") + 4;
  int count = 0;
  const auto [end, parsed] = std::from_chars(name.data() + of, name.data() + name.size(), count);
  constexpr int kMaxShards = 1000000;  // as generate --shard allows
  if (parsed != std::errc() || count < 1 || count > kMaxShards) {
    throw StoreError(
        fmt::format("{}: the shard count in its name is not a number of shards (1 to {})",
                    found.front(), kMaxShards));
  }
  constexpr size_t kListedMissing = 20;  // missing shards named; the rest are counted
  std::vector<std::string> missing;
  size_t missing_count = 0;
  std::vector<std::string> shards;
  for (int index = 0; index < count; ++index) {
    const std::string path = ShardStorePath(out_path, {index, count});
    if (fs::exists(path)) {
      shards.push_back(path);
      continue;
    }
    if (++missing_count > kListedMissing) continue;
    const std::string journal = path + ".journal";
    missing.push_back(
        fs::exists(journal)
            ? fmt::format("{} (started, not finished: its journal {} holds {} images)", path,
                          journal, HintJournal::ReadEntries(journal).size())
            : path);
  }
  if (missing_count > 0) {
    std::string text;
    for (const std::string& path : missing) text += "\n  " + path;
    if (missing_count > missing.size()) {
      text += fmt::format("\n  ... and {} more", missing_count - missing.size());
    }
    throw StoreError(fmt::format("{} of the {} shards of {} are missing; re-run them:{}",
                                 missing_count, count, out_path, text));
  }
  if (shards.size() != found.size()) {
    throw StoreError(fmt::format("{} holds shard stores of more than one shard count: {} and {}",
                                 fs::path(out_path).parent_path().string(), found.front(),
                                 found.back()));
  }
  return shards;
}

}  // namespace

void AddMergeCommand(CLI::App& app, int* status) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* command = app.add_subcommand(
      "merge",
      "Join the shard stores of a sharded generate run into one store (chunks copied, or "
      "encoded again with --codec / --deflate-level)");
  command
      ->add_option("--out", args->out_path,
                   "the merged store: the --out given to every shard of generate")
      ->required()
      ->check(InExistingFolder());
  command->add_option("shards", args->shard_paths,
                      "shard stores (default: every <out stem>.shard-K-of-N.h5 beside --out)");
  AddChoiceOption<StoreCodec>(command, "--codec", &args->codec,
                              "compress the merged store with this codec, decoding and encoding "
                              "every image again (default: copy the shards' chunks)");
  command
      ->add_option("--deflate-level", args->deflate_level,
                   "deflate level 0..9 of the images encoded again (given alone: every image "
                   "again, in the shards' codec)")
      ->check(CLI::Range(0, 9));
  AddOverwriteOption(command, &args->overwrite);
  command->callback([args, status] {
    const std::vector<std::string> shards =
        args->shard_paths.empty() ? DiscoverShards(args->out_path) : args->shard_paths;
    MergeCoding coding;
    if (!args->codec.empty()) coding.codec = RequireValueNamed<StoreCodec>(args->codec, "--codec");
    coding.deflate_level = args->deflate_level;
    const MergeSummary summary = MergeShardStores(shards, args->out_path, coding, args->overwrite);
    fmt::print("merge: {} shards, {} images: {} done, {} failed -> {} ({:.1f} MB{})\n",
               summary.shards, summary.rows, summary.done, summary.failed, args->out_path,
               summary.store_bytes / 1e6, summary.reencoded ? ", encoded again" : "");
    *status = summary.failed > 0 ? kExitSomeFailed : kExitOk;
  });
}

}  // namespace depth_hints::cli
