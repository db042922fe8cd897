#include "pipeline/generate_pipeline.h"

#include <fmt/format.h>
#include <sys/statvfs.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "dataset/input_text.h"
#include "dataset/split_list.h"
#include "image/stereo_pair.h"
#include "pipeline/cross_checked_hints.h"
#include "pipeline/extra_candidate.h"
#include "pipeline/generate_check.h"
#include "pipeline/generate_job.h"
#include "pipeline/hint_job.h"
#include "store/hint_journal.h"
#include "store/hint_store_reader.h"
#include "store/hint_store_writer.h"
#include "store/store_attributes.h"
#include "store/store_identity.h"
#include "util/memory.h"
#include "util/output_file.h"
#include "util/timing.h"

// The run of a `generate` job: the TBB pipeline that makes its rows into the journal, and the
// store assembled from the journal; the inputs are planned in generate_inputs.cc, the summary
// in generate_summary.cc.

namespace depth_hints {

using generate_internal::CompleteStoreOf;
using generate_internal::Job;
using generate_internal::NearbyKittiRoot;
using generate_internal::PairFiles;
using generate_internal::PlanJob;
using generate_internal::ValidateOptions;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// How often the journal is made durable against a crash of the machine (a killed process
// loses nothing written before it died).
constexpr double kJournalSyncSeconds = 10.0;

// One image travelling through the pipeline.
struct ImageTask {
  size_t row = 0;
  ImageRecord record;
  PairFiles files;
  bool other_side_listed = false;   // its pair's other side is a row of the job too
  std::optional<EncodedHint> hint;  // set when the image succeeded
  StageSeconds seconds;
};

// An image that failed in this run: its row and, unless its row holds it already, the reason.
struct FailedRow {
  size_t row = 0;
  std::string error;
};

// The rows made from one stereo pair: both sides of a frame when the job has both, so the pair
// is decoded and resized once for the two of them.
struct PairTask {
  std::vector<ImageTask> images;
};

// Runs `work`; an error of the input (a file, the memory left, OpenCV on this pair) becomes the
// failure of every task in `tasks`, named after `file`.
template <typename Work>
void RecordFailure(const std::vector<ImageTask*>& tasks, const std::string& file, Work&& work) {
  std::string error;
  try {
    work();
    return;
  } catch (const InputError& input_error) {
    error = input_error.what();
  } catch (const std::bad_alloc&) {
    // One image too large for the memory left fails alone; the others go on.
    error = fmt::format("{}: out of memory while making the hint of this pair", file);
  } catch (const cv::Exception& cv_error) {
    error = fmt::format("{}: {}", file,
                        cv_error.code == cv::Error::StsNoMem
                            ? std::string("out of memory while making the hint of this pair")
                            : "OpenCV failed on this pair: " + cv_error.msg);
  }
  for (ImageTask* task : tasks) {
    task->record.status = ImageStatus::kFailed;
    task->record.error = error;
  }
}

// Loads the pair once, then makes its sides in parallel (so that an idle thread takes one at
// the end of a run), each with the workspace of the thread that makes it.
void ComputePair(const GenerateOptions& options, const SweepMatcher& matcher,
                 const HintCamera& camera,
                 tbb::enumerable_thread_specific<FusionWorkspace>* workspaces,
                 PairTask& pair_task) {
  std::vector<ImageTask*> tasks;  // rows that failed before any work are not in the pipeline
  for (ImageTask& task : pair_task.images) tasks.push_back(&task);
  const PairFiles& files = tasks.front()->files;
  const cv::Size hint_size(camera.width, camera.height);
  StereoPair pair;
  bool loaded = false;
  RecordFailure(tasks, files.left, [&] {
    const auto start = Clock::now();
    pair = LoadStereoPairFiles(files.left, files.right, hint_size);
    tasks.front()->seconds.read = SecondsSince(start);
    if (options.native_size && pair.source_size != hint_size) {
      throw InputError(fmt::format(
          "{} is {}x{}, but this store holds the native size of its first image, {}x{}: give "
          "--size to resize images of several sizes",
          files.left, pair.source_size.width, pair.source_size.height, hint_size.width,
          hint_size.height));
    }
    loaded = true;
  });
  if (!loaded) return;
  std::vector<FusedHint> checked_hints;
  std::vector<HintTimings> checked_timings(tasks.size());
  if (options.cross_check_pixels > 0) {
    bool made = false;
    RecordFailure(tasks, files.left, [&] {
      std::vector<Side> sides;
      std::vector<bool> checked;
      for (const ImageTask* task : tasks) {
        sides.push_back(task->record.id.side);
        checked.push_back(task->other_side_listed);
      }
      checked_hints =
          MakeCrossCheckedHints(pair, sides, checked, matcher, camera, options.fusion,
                                options.cross_check_pixels, workspaces, &checked_timings);
      made = true;
    });
    if (!made) return;
  }
  tbb::parallel_for(size_t{0}, tasks.size(), [&](size_t side) {
    ImageTask* task = tasks[side];
    RecordFailure({task}, files.left, [&] {
      HintTimings timings = checked_timings[side];
      std::optional<FusionCandidate> extra;
      if (!options.extra_candidates.empty()) {
        extra = FusionCandidate{
            ExtraCandidateDisparity(ExtraCandidatePath(options.extra_candidates, task->record.id),
                                    hint_size),
            static_cast<uint8_t>(matcher.config().settings.size())};
      }
      const FusedHint hint = checked_hints.empty()
                                 ? MakeHint(pair, task->record.id.side, matcher, camera,
                                            options.fusion, &workspaces->local(), &timings,
                                            extra ? &*extra : nullptr, !options.no_sweep)
                                 : std::move(checked_hints[side]);
      task->seconds.match = timings.match;
      task->seconds.fuse = timings.fuse;
      const auto encode_start = Clock::now();
      task->hint = EncodeHint(hint, options.deflate_level, options.codec);
      task->seconds.encode = SecondsSince(encode_start);
      task->record.source_width = pair.source_size.width;
      task->record.source_height = pair.source_size.height;
      task->record.coverage = static_cast<float>(hint.coverage);
      task->record.status = ImageStatus::kDone;
    });
  });
}

// The rows still to make (not journaled, their pair found), grouped by stereo pair (the two sides
// of a frame, wherever the split lists them), in the order of each pair's first row.
std::vector<std::vector<size_t>> PairsToMake(const Job& job, const std::vector<bool>& journaled) {
  std::vector<std::vector<size_t>> pairs;
  std::map<std::pair<std::string, std::string>, size_t> pair_of_files;
  for (size_t row = 0; row < job.rows.size(); ++row) {
    const PairFiles& files = job.files[row];
    if (journaled[row] || files.left.empty()) continue;
    const auto [found, added] =
        pair_of_files.emplace(std::make_pair(files.left, files.right), pairs.size());
    if (added) {
      pairs.push_back({row});
    } else {
      pairs[found->second].push_back(row);
    }
  }
  return pairs;
}

// Everything the journaled images depend on: a journal is only resumed by the same job.
std::string JobText(const Job& job, const GenerateOptions& options) {
  nlohmann::ordered_json text;
  for (const auto& [name, value] : AttributeValues(job.attributes)) text[name] = value;
  text["deflate_level"] = options.deflate_level;
  text["rows"] = job.rows.size();
  // --skip-missing: which lines were left out (the rows alone could be the same number).
  if (options.skip_missing) {
    std::string skipped;
    for (const std::string& line : job.skipped_lines) skipped += line + '\n';
    text["skipped_lines_sha256"] = Sha256Hex(skipped);
  }
  // Which kind of file each row reads (--image-ext): a journal of PNG hints is not resumed with
  // JPEG images.
  text["jpeg_rows"] = std::count_if(job.rows.begin(), job.rows.end(), [](const ImageRecord& row) {
    const std::string extension = fs::path(row.image_path).extension().string();
    return extension == ".jpg" || extension == ".jpeg";
  });
  if (job.placement) {
    text["shard"] = fmt::format("{}/{}", job.placement->index, job.placement->count);
  }
  return text.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The rows a journal holds (resumed, or journaled by --retry-failed); throws StoreError if an
// entry does not match its row.
std::vector<bool> JournaledRows(const HintJournal& journal, const Job& job) {
  std::vector<bool> journaled(job.rows.size(), false);
  for (const JournalEntry& entry : journal.entries()) {
    if (entry.row >= job.rows.size() || entry.image != SplitLineText(job.rows[entry.row].id)) {
      throw StoreError(fmt::format("{}: its entry for row {} ({}) does not match the split list",
                                   journal.path(), entry.row, entry.image));
    }
    journaled[entry.row] = true;
  }
  return journaled;
}

// The bytes of the encoded hints in the journal: the store less its index and metadata.
uint64_t JournalHintBytes(const HintJournal& journal) {
  uint64_t bytes = 0;
  for (const JournalEntry& entry : journal.entries()) {
    bytes += uint64_t{entry.disparity_bytes} + entry.setting_bytes + entry.confidence_bytes;
  }
  return bytes;
}

// Throws StoreError unless the store's folder has room for the chunks in the journal plus the
// index and some slack. HDF5 1.10 cannot be trusted to fail cleanly when a write runs out of
// space (a failed close leaves it crashing at exit), so a full disk is caught here instead.
void CheckRoomForStore(const Job& job, const HintJournal& journal) {
  uint64_t needed = (uint64_t{1} << 20) + job.rows.size() * 256 + JournalHintBytes(journal);
  needed += needed / 50;
  const fs::path folder = fs::absolute(job.store_path).parent_path();
  struct statvfs disk {};
  if (statvfs(folder.c_str(), &disk) != 0) return;  // unknown: let the writes tell
  const uint64_t available = static_cast<uint64_t>(disk.f_bavail) * disk.f_frsize;
  if (available < needed) {
    throw StoreError(
        fmt::format("{}: no space left on device for the store: it needs {:.1f} MB, "
                    "{:.1f} MB are free",
                    folder.string(), needed / 1e6, available / 1e6));
  }
}

// Writes the store from the journal and the failures, then renames it into place.
void AssembleStore(const Job& job, const HintJournal& journal,
                   const std::vector<FailedRow>& failures) {
  try {
    CheckRoomForStore(job, journal);
    HintStoreWriter writer(job.partial_path, job.attributes, job.rows, job.placement);
    for (const JournalEntry& entry : journal.entries()) {
      ImageRecord record = job.rows[entry.row];
      record.source_width = entry.source_width;
      record.source_height = entry.source_height;
      record.coverage = entry.coverage;
      writer.WriteHint(entry.row, journal.ReadHint(entry), record);
    }
    for (const FailedRow& failure : failures) {
      ImageRecord record = job.rows[failure.row];
      record.status = ImageStatus::kFailed;
      if (!failure.error.empty()) record.error = failure.error;
      writer.WriteFailure(failure.row, record);
    }
    writer.Close();
    PublishFile(job.partial_path, job.store_path);
  } catch (const std::runtime_error& error) {  // StoreError, OutputError
    std::error_code ignored;
    fs::remove(job.partial_path, ignored);
    throw StoreError(
        fmt::format("{}; the {} images done are kept in {}: re-run the same command "
                    "to make the store from them",
                    error.what(), journal.entries().size(), journal.path()));
  }
}

// Throws std::runtime_error when a file is at job.store_path that generate did not make for this
// job: one that is not a hint store (always), or a store of another job (different attributes
// or rows) unless `restart`.
void CheckStoreIsOurs(const Job& job, bool restart) {
  std::error_code error;
  if (!fs::exists(job.store_path, error)) return;
  std::string difference;
  try {
    const HintStoreReader store(job.store_path);
    difference = AttributeDifference(store.attributes(), "the store", job.attributes, "this job");
    if (difference.empty() && store.size() != job.rows.size()) {
      difference = fmt::format("it has {} rows, this job {}", store.size(), job.rows.size());
    }
    for (size_t row = 0; difference.empty() && row < store.size(); ++row) {
      if (!(store.record(row).id == job.rows[row].id)) {
        difference = fmt::format("its row {} is {}, this job's is {}", row,
                                 ShortText(SplitLineText(store.record(row).id)),
                                 ShortText(SplitLineText(job.rows[row].id)));
      }
    }
  } catch (const StoreError& not_a_store) {
    throw std::runtime_error(fmt::format(
        "{} exists and is not a hint store ({}); generate replaces only a store it made for the "
        "same job: move the file away or give another --out; nothing was changed",
        job.store_path, not_a_store.what()));
  }
  if (!difference.empty() && !restart) {
    throw std::runtime_error(fmt::format(
        "{} is a store of another job ({}): --restart replaces it, or give another --out; "
        "nothing was changed",
        job.store_path, difference));
  }
}

// --retry-failed on a complete store of this job: its done rows go to the new `journal`, chunks
// encoded again from the store's hints (the same bytes: the same data at the same deflate
// level), so that the run makes only the failed rows and the done ones stay as they are.
void JournalDoneRows(const Job& job, const GenerateOptions& options, HintJournal& journal) {
  const HintStoreReader store(job.store_path);
  for (size_t row = 0; row < store.size(); ++row) {
    const ImageRecord& record = store.record(row);
    if (record.status != ImageStatus::kDone) continue;
    journal.Append(row, SplitLineText(record.id), record,
                   EncodeHint(store.ReadHint(row), options.deflate_level, options.codec));
  }
  journal.Sync();
}

}  // namespace

GenerateSummary RunGenerate(const GenerateOptions& options, const ProgressCallback& progress,
                            const StopCheck& stop, std::atomic<int>* in_flight) {
  const auto start = Clock::now();
  ValidateOptions(options);
  const Job job = PlanJob(options);
  // Rows whose pair was found and could be read carry its files; a job with none has the wrong
  // root or list, and is refused before anything is written.
  if (std::all_of(job.files.begin(), job.files.end(),
                  [](const PairFiles& pair) { return pair.left.empty(); })) {
    const std::optional<std::string> root =
        options.kitti_root.empty()
            ? std::nullopt
            : NearbyKittiRoot(options.kitti_root, job.rows, options.image_extension);
    throw std::runtime_error(fmt::format("nothing was written at {}: none of the {} images of {} "
                                         "can be made (the first: {})",
                                         job.store_path, job.rows.size(), job.attributes.split_path,
                                         job.rows.front().error) +
                             SuggestedRootText(root));
  }
  CheckOutputTarget(SummaryPath(job.store_path), SummaryRule(job.store_path, options.overwrite));
  OutputRule store_rule;  // the store is kept or replaced by CheckStoreIsOurs' rule; never a link
  store_rule.job = JobIdentity("generate", job.store_path);
  store_rule.overwrite = true;
  CheckOutputTarget(job.store_path, store_rule);
  CheckOutputTarget(job.partial_path, store_rule);
  std::error_code error;
  // A journal there is resumed (or refused as another job's): the store beside it may be the one
  // a --restart run that was stopped is replacing.
  CheckStoreIsOurs(job, options.restart || fs::exists(job.journal_path, error));
  // Locked before anything is written or removed: a second run of the job stops here.
  HintJournal journal(job.journal_path, JobText(job, options), options.restart);
  if (options.skip_missing) WriteSkippedList(job.store_path, job.skipped_lines, options.overwrite);
  const auto note_skipped = [&](GenerateSummary* summary) {
    if (!options.skip_missing) return;
    summary->lines_skipped = job.skipped_lines.size();
    summary->skipped_list_path = SkippedListPath(job.store_path);
  };
  if (journal.created() && !options.restart) {
    std::optional<GenerateSummary> complete = CompleteStoreOf(job);
    if (complete && (!options.retry_failed || complete->images_failed == 0)) {
      journal.Remove();
      note_skipped(&*complete);
      complete->shard = options.shard;
      generate_internal::CountCrossChecked(job, &*complete);
      complete->wall_seconds = SecondsSince(start);
      complete->peak_memory_mib = PeakMemoryMiB();
      return *complete;
    }
    if (options.retry_failed) {
      if (!complete) {
        journal.Remove();
        throw std::invalid_argument(fmt::format(
            "--retry-failed: {} is not a complete store of this job, and there is no journal "
            "{} of it: there are no failed rows to retry (run without --retry-failed)",
            job.store_path, job.journal_path));
      }
      JournalDoneRows(job, options, journal);
    }
  }
  const std::vector<bool> journaled = JournaledRows(journal, job);
  // The store at --out (complete, of this job or, with --restart, of another) stays until the
  // new one replaces it whole; a .partial of an assembly that was cut short is ours to remove.
  fs::remove(job.partial_path, error);

  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, threads);
  const size_t tokens = options.pairs_in_flight > 0 ? options.pairs_in_flight : 2 * threads;
  const SweepMatcher matcher(job.attributes.sweep, options.matcher);
  // Fusion never waits on TBB, so a thread never uses its workspace for two images at once.
  tbb::enumerable_thread_specific<FusionWorkspace> workspaces;

  GenerateSummary summary;
  summary.store_path = job.store_path;
  summary.journal_path = job.journal_path;
  summary.shard = options.shard;
  note_skipped(&summary);
  summary.images_total = job.rows.size();
  summary.images_resumed = journal.entries().size();
  summary.journal_entries_dropped = journal.dropped();
  summary.images_done = summary.images_resumed;
  double coverage_sum = 0;
  for (const JournalEntry& entry : journal.entries()) coverage_sum += entry.coverage;
  const auto stop_signal = [&stop] { return stop ? stop() : 0; };
  std::vector<FailedRow> failures;
  // Rows whose images are missing or unreadable (or whose line is bad) fail without any work:
  // counted before the first image, so that rate and ETA count only images that are made.
  for (size_t row = 0; row < job.rows.size(); ++row) {
    if (journaled[row] || !job.files[row].left.empty()) continue;
    AddFailure(&summary, {SplitLineText(job.rows[row].id), job.rows[row].error});
    failures.push_back({row, std::string()});  // the row holds its error
    ++summary.images_unread;
  }
  const std::vector<std::vector<size_t>> pairs = PairsToMake(job, journaled);
  size_t next_pair = 0;
  if (progress) {
    progress(summary.images_done + summary.images_failed, summary.images_failed,
             summary.images_total);
  }
  const auto pipeline_start = Clock::now();
  auto last_sync = pipeline_start;
  const auto write = [&](ImageTask& task) {
    const auto write_start = Clock::now();
    StageSeconds& total = summary.stage_seconds;
    total.read += task.seconds.read;
    total.match += task.seconds.match;
    total.fuse += task.seconds.fuse;
    total.encode += task.seconds.encode;
    if (task.hint) {
      journal.Append(task.row, SplitLineText(task.record.id), task.record, *task.hint);
      ++summary.images_done;
      coverage_sum += task.record.coverage;
    } else {
      AddFailure(&summary, {SplitLineText(task.record.id), task.record.error});
      // A bad line's row holds its error already: only the row number is kept for it.
      failures.push_back({task.row, task.record.error == job.rows[task.row].error
                                        ? std::string()
                                        : std::move(task.record.error)});
    }
    if (SecondsSince(last_sync) > kJournalSyncSeconds) {
      journal.Sync();
      last_sync = Clock::now();
    }
    total.write += SecondsSince(write_start);
    if (progress) {
      progress(summary.images_done + summary.images_failed, summary.images_failed,
               summary.images_total);
    }
  };
  try {
    tbb::parallel_pipeline(
        tokens, tbb::make_filter<void, std::shared_ptr<PairTask>>(
                    tbb::filter_mode::serial_in_order,
                    [&](tbb::flow_control& flow) -> std::shared_ptr<PairTask> {
                      if (next_pair == pairs.size() || stop_signal() != 0) {
                        flow.stop();
                        return nullptr;
                      }
                      auto task = std::make_shared<PairTask>();
                      for (size_t row : pairs[next_pair]) {
                        ImageTask& image = task->images.emplace_back();
                        image.row = row;
                        image.files = job.files[row];
                        image.other_side_listed = job.other_side_listed[row];
                        image.record = job.rows[row];
                      }
                      ++next_pair;
                      return task;
                    }) &
                    tbb::make_filter<std::shared_ptr<PairTask>, std::shared_ptr<PairTask>>(
                        tbb::filter_mode::parallel,
                        [&](std::shared_ptr<PairTask> task) -> std::shared_ptr<PairTask> {
                          if (stop_signal() != 0) return nullptr;  // dropped: a re-run makes it
                          const int images = static_cast<int>(task->images.size());
                          if (in_flight) *in_flight += images;
                          ComputePair(options, matcher, job.attributes.camera, &workspaces, *task);
                          if (in_flight) *in_flight -= images;
                          return task;
                        }) &
                    tbb::make_filter<std::shared_ptr<PairTask>, void>(
                        tbb::filter_mode::serial_in_order, [&](std::shared_ptr<PairTask> task) {
                          if (!task) return;
                          for (ImageTask& image : task->images) write(image);
                        }));
    journal.Sync();
    summary.run_seconds = SecondsSince(pipeline_start);
  } catch (const StoreError& failure) {
    throw StoreError(
        fmt::format("{}; the {} images done so far are kept in {}: re-run the same "
                    "command to resume",
                    failure.what(), journal.entries().size(), journal.path()));
  }

  if (summary.images_done + summary.images_failed < summary.images_total) {
    summary.interrupted_by = stop_signal();
  } else {
    AssembleStore(job, journal, failures);
    summary.hint_bytes = JournalHintBytes(journal);
    journal.Remove();
  }
  summary.wall_seconds = SecondsSince(start);
  const size_t finished =
      summary.images_done - summary.images_resumed + summary.images_failed - summary.images_unread;
  summary.images_per_second = finished / std::max(summary.run_seconds, 1e-9);
  summary.mean_coverage = summary.images_done > 0 ? coverage_sum / summary.images_done : 0.0;
  generate_internal::CountCrossChecked(job, &summary);
  summary.store_bytes = summary.interrupted_by ? 0 : fs::file_size(job.store_path, error);
  summary.peak_memory_mib = PeakMemoryMiB();
  WriteSummary(summary, options.overwrite);
  return summary;
}

}  // namespace depth_hints
