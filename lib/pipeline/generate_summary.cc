#include "pipeline/generate_summary.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dataset/input_text.h"
#include "pipeline/generate_job.h"
#include "pipeline/stop_signals.h"
#include "store/hint_store_reader.h"
#include "store/store_identity.h"

// The summary of a `generate` run: its JSON and, for a store already complete, the summary of
// the store.

namespace depth_hints {

namespace fs = std::filesystem;

// The output rule of the summary JSON: an existing one is this job's when generate wrote it for
// the same store (its "made_by", or the "store" of a summary written before "made_by" was).
OutputRule SummaryRule(const std::string& store_path, bool overwrite) {
  OutputRule rule;
  rule.job = JobIdentity("generate", store_path);
  rule.overwrite = overwrite;
  rule.made_for_job = [job = rule.job, store = EscapeText(store_path)](const std::string& path) {
    std::ifstream file(path);
    const nlohmann::json json = nlohmann::json::parse(file, nullptr, false);
    if (!json.is_object()) return false;
    const auto made_by = json.find("made_by");
    if (made_by != json.end()) return *made_by == EscapeText(job);
    return json.contains("images_total") && json.value("store", nlohmann::json()) == store;
  };
  return rule;
}

// Writes the summary JSON whole or not at all (the output rule: a temporary renamed into place).
void WriteSummary(const GenerateSummary& summary, bool overwrite) {
  const std::string path = SummaryPath(summary.store_path);
  try {
    WriteOutputFile(path, SummaryToJson(summary) + "\n",
                    SummaryRule(summary.store_path, overwrite));
  } catch (const OutputError& error) {
    throw StoreError(fmt::format("cannot write the summary: {}", error.what()));
  }
}

std::string SkippedListPath(const std::string& store_path) {
  return fs::path(store_path).replace_extension(".skipped.txt").string();
}

void WriteSkippedList(const std::string& store_path, const std::vector<std::string>& lines,
                      bool overwrite) {
  std::string text;
  for (const std::string& line : lines) text += line + '\n';
  const std::string path = SkippedListPath(store_path);
  const OutputRule summary_rule = SummaryRule(store_path, false);
  OutputRule rule = summary_rule;
  rule.overwrite = overwrite;
  rule.made_for_job = [&](const std::string& existing) {
    std::error_code error;
    if (fs::file_size(existing, error) == text.size()) {  // read only a file of the list's size
      std::ifstream file(existing, std::ios::binary);
      if (std::string((std::istreambuf_iterator<char>(file)), {}) == text) return true;
    }
    const std::string summary = SummaryPath(store_path);
    if (!fs::exists(summary, error) || !summary_rule.made_for_job(summary)) return false;
    std::ifstream summary_file(summary);
    const nlohmann::json json = nlohmann::json::parse(summary_file, nullptr, false);
    return json.is_object() && json.value("skipped_list", nlohmann::json()) == EscapeText(path);
  };
  try {
    WriteOutputFile(path, text, rule);
  } catch (const OutputError& error) {
    throw StoreError(fmt::format("cannot write the list of skipped lines: {}", error.what()));
  }
}

namespace generate_internal {

// The summary of the store at job.store_path if it is complete and of this very job (same
// attributes and rows), else nullopt.
std::optional<GenerateSummary> CompleteStoreOf(const Job& job) {
  std::error_code error;
  if (!fs::exists(job.store_path, error)) return std::nullopt;
  try {
    const HintStoreReader store(job.store_path);
    if (store.size() != job.rows.size() ||
        !AttributeDifference(store.attributes(), "the store", job.attributes, "this job").empty()) {
      return std::nullopt;
    }
    GenerateSummary summary;
    double coverage_sum = 0;
    for (size_t row = 0; row < store.size(); ++row) {
      const ImageRecord& record = store.record(row);
      // A done row must have read the file this job would read (--image-ext); a failed row's
      // file may have appeared since (what --retry-failed is for).
      if (!(record.id == job.rows[row].id) || record.status == ImageStatus::kPending ||
          (record.status == ImageStatus::kDone && record.image_path != job.rows[row].image_path)) {
        return std::nullopt;
      }
      if (record.status == ImageStatus::kDone) {
        ++summary.images_done;
        coverage_sum += record.coverage;
      } else {
        AddFailure(&summary, {SplitLineText(record.id), record.error});
        if (!job.files[row].left.empty()) ++summary.failed_now_makeable;
      }
    }
    summary.store_path = job.store_path;
    summary.journal_path = job.journal_path;
    summary.images_total = store.size();
    summary.images_resumed = summary.images_done;
    summary.mean_coverage = summary.images_done > 0 ? coverage_sum / summary.images_done : 0.0;
    summary.store_bytes = fs::file_size(job.store_path, error);
    summary.was_complete = true;
    return summary;
  } catch (const StoreError&) {
    return std::nullopt;  // not a store of ours: made again
  }
}

}  // namespace generate_internal

std::string SummaryPath(const std::string& store_path) {
  return fs::path(store_path).replace_extension(".summary.json").string();
}

void AddFailure(GenerateSummary* summary, ImageFailure failure) {
  ++summary->images_failed;
  if (summary->failures.size() < kListedFailures) summary->failures.push_back(std::move(failure));
}

std::string SummaryToJson(const GenerateSummary& summary) {
  nlohmann::ordered_json json;
  json["store"] = EscapeText(summary.store_path);
  json["made_by"] = EscapeText(JobIdentity("generate", summary.store_path));
  json["complete"] = summary.interrupted_by == 0;
  json["interrupted_by"] =
      summary.interrupted_by ? nlohmann::json(SignalName(summary.interrupted_by)) : nullptr;
  json["journal"] = EscapeText(summary.journal_path);
  json["shard"] =
      summary.shard
          ? nlohmann::json(fmt::format("{}/{}", summary.shard->index, summary.shard->count))
          : nullptr;
  json["images_total"] = summary.images_total;
  json["images_done"] = summary.images_done;
  json["images_failed"] = summary.images_failed;
  json["images_resumed"] = summary.images_resumed;
  json["images_unread"] = summary.images_unread;
  json["lines_skipped"] = summary.lines_skipped;
  json["skipped_list"] = summary.skipped_list_path.empty()
                             ? nlohmann::json()
                             : nlohmann::json(EscapeText(summary.skipped_list_path));
  json["images_pending"] = summary.images_total - summary.images_done - summary.images_failed;
  json["mean_coverage"] = summary.mean_coverage;
  json["wall_seconds"] = summary.wall_seconds;
  json["run_seconds"] = summary.run_seconds;
  json["images_per_second"] = summary.images_per_second;
  const StageSeconds& s = summary.stage_seconds;
  json["stage_seconds"] = {{"read", s.read},
                           {"match", s.match},
                           {"fuse", s.fuse},
                           {"encode", s.encode},
                           {"write", s.write}};
  json["store_bytes"] = summary.store_bytes;
  json["store_bytes_per_image"] =
      summary.images_done > 0 ? summary.store_bytes / summary.images_done : 0;
  json["peak_memory_mib"] = summary.peak_memory_mib;
  json["journal_entries_dropped"] = summary.journal_entries_dropped;
  json["images_cross_checked"] = summary.images_cross_checked;
  json["images_one_sided"] = summary.images_one_sided;
  json["one_sided"] = nlohmann::json::array();
  for (const std::string& image : summary.one_sided) json["one_sided"].push_back(EscapeText(image));
  json["failures_not_listed"] = summary.images_failed - summary.failures.size();
  json["failures"] = nlohmann::json::array();
  for (const ImageFailure& failure : summary.failures) {
    json["failures"].push_back(
        {{"image", EscapeText(failure.image)}, {"reason", EscapeText(failure.reason)}});
  }
  // Every text is EscapeText'd; replacing invalid UTF-8 is a second guard, never an error.
  return json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace depth_hints
