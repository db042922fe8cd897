#include "eval/depth_evaluation.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>

#include "dataset/csv.h"
#include "eval/report_fields.h"

namespace depth_hints {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mean of the finite values added.
class Mean {
 public:
  void Add(double value) {
    if (std::isfinite(value)) {
      sum_ += value;
      ++count_;
    }
  }
  double Value() const { return count_ == 0 ? kNaN : sum_ / static_cast<double>(count_); }

 private:
  double sum_ = 0.0;
  size_t count_ = 0;
};

GroupSummary Summarize(const DepthEvaluation& evaluation, const std::vector<size_t>& images,
                       size_t source, const std::string& group) {
  GroupSummary summary;
  summary.group = group;
  summary.source = evaluation.sources[source];
  Mean coverage, abs_rel, sq_rel, rmse, rmse_log, a1, a2, a3, d1;
  for (const size_t index : images) {
    const ImageEvaluation& image = evaluation.images[index];
    if (image.outcome != ImageOutcome::kScored || !image.scores[source]) continue;
    const DepthScore& score = *image.scores[source];
    ++summary.images;
    summary.gt_pixels += score.gt_pixels;
    summary.scored_pixels += score.scored_pixels;
    coverage.Add(score.coverage);
    if (score.scored_pixels == 0) continue;
    ++summary.scored_images;
    abs_rel.Add(score.metrics.abs_rel);
    sq_rel.Add(score.metrics.sq_rel);
    rmse.Add(score.metrics.rmse);
    rmse_log.Add(score.metrics.rmse_log);
    a1.Add(score.metrics.a1);
    a2.Add(score.metrics.a2);
    a3.Add(score.metrics.a3);
    d1.Add(score.d1);
  }
  summary.coverage = coverage.Value();
  summary.metrics = {abs_rel.Value(), sq_rel.Value(), rmse.Value(), rmse_log.Value(),
                     a1.Value(),      a2.Value(),     a3.Value()};
  summary.d1 = d1.Value();
  return summary;
}

std::vector<GroupSummary> SummarizeGroup(const DepthEvaluation& evaluation,
                                         const std::vector<size_t>& images,
                                         const std::string& group) {
  std::vector<GroupSummary> summaries;
  for (size_t source = 0; source < evaluation.sources.size(); ++source) {
    summaries.push_back(Summarize(evaluation, images, source, group));
  }
  return summaries;
}

// Figures of one table row, in column order.
std::vector<double> Figures(double coverage, const DepthMetrics& metrics, double d1) {
  return {coverage,     metrics.abs_rel,  metrics.sq_rel,
          metrics.rmse, metrics.rmse_log, metrics.a1,
          metrics.a2,   metrics.a3,       d1};
}

const char* const kFigureNames[] = {"coverage", "abs_rel", "sq_rel", "rmse", "rmse_log",
                                    "a1",       "a2",      "a3",     "d1"};

std::string TextFigures(const std::vector<double>& figures) {
  std::string text;
  for (size_t i = 0; i < figures.size(); ++i) {
    const int width = i == 3 ? 7 : 9;
    text += std::isfinite(figures[i])
                ? fmt::format(" {:>{}.{}f}", figures[i], width, i == 3 ? 3 : 4)
                : fmt::format(" {:>{}}", "-", width);
  }
  return text;
}

std::string TextHeader(const std::string& key, size_t key_width) {
  return fmt::format("{:<{}} {:<12} {:>7} {:>9} {:>9} {:>9} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9}\n",
                     key, key_width, "source", "images", "coverage", "abs_rel", "sq_rel", "rmse",
                     "rmse_log", "d<1.25", "d<1.25^2", "d<1.25^3", "D1");
}

std::string TextSummaries(const std::vector<GroupSummary>& summaries, size_t key_width) {
  std::string text;
  for (const GroupSummary& summary : summaries) {
    text += fmt::format("{:<{}} {:<12} {:>7}{}\n", summary.group, key_width, summary.source,
                        summary.images,
                        TextFigures(Figures(summary.coverage, summary.metrics, summary.d1)));
  }
  return text;
}

nlohmann::json JsonFigures(const std::vector<double>& figures) {
  nlohmann::json json = nlohmann::json::object();
  for (size_t i = 0; i < figures.size(); ++i) json[kFigureNames[i]] = JsonNumber(figures[i]);
  return json;
}

nlohmann::json JsonSummary(const GroupSummary& summary) {
  nlohmann::json json = JsonFigures(Figures(summary.coverage, summary.metrics, summary.d1));
  json["group"] = summary.group;
  json["source"] = summary.source;
  json["images"] = summary.images;
  json["scored_images"] = summary.scored_images;
  json["gt_pixels"] = summary.gt_pixels;
  json["scored_pixels"] = summary.scored_pixels;
  return json;
}

std::string CsvFigures(const std::vector<double>& figures) {
  std::string text;
  for (const double figure : figures) {
    text += std::isfinite(figure) ? fmt::format(",{}", figure) : std::string(",");
  }
  return text;
}

}  // namespace

const char* OutcomeName(ImageOutcome outcome) {
  switch (outcome) {
    case ImageOutcome::kScored:
      return "scored";
    case ImageOutcome::kNoGroundTruth:
      return "no GT";
    case ImageOutcome::kNoHint:
      return "no hint";
    case ImageOutcome::kFailed:
      return "failed";
  }
  return "unknown";
}

std::vector<GroupSummary> SummarizeBySequence(const DepthEvaluation& evaluation) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<size_t>> members;
  for (size_t i = 0; i < evaluation.images.size(); ++i) {
    const std::string& sequence = evaluation.images[i].id.sequence;
    auto [entry, inserted] = members.try_emplace(sequence);
    if (inserted) order.push_back(sequence);
    entry->second.push_back(i);
  }
  std::vector<GroupSummary> summaries;
  for (const std::string& sequence : order) {
    for (GroupSummary& summary : SummarizeGroup(evaluation, members[sequence], sequence)) {
      summaries.push_back(std::move(summary));
    }
  }
  return summaries;
}

std::vector<GroupSummary> SummarizeOverall(const DepthEvaluation& evaluation) {
  std::vector<size_t> all(evaluation.images.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  return SummarizeGroup(evaluation, all, "overall");
}

std::string FormatEvaluationText(const DepthEvaluation& evaluation) {
  size_t scored = 0, skipped = 0, failed = 0, key_width = 7;
  for (const ImageEvaluation& image : evaluation.images) {
    scored += image.outcome == ImageOutcome::kScored;
    failed += image.outcome == ImageOutcome::kFailed;
    skipped +=
        image.outcome == ImageOutcome::kNoGroundTruth || image.outcome == ImageOutcome::kNoHint;
    key_width = std::max(key_width, ToString(image.id).size());
  }
  std::string text = fmt::format(
      "{}\n{} images: {} scored, {} skipped (no GT or no hint), {} "
      "failed\n\nPer image\n",
      evaluation.protocol, evaluation.images.size(), scored, skipped, failed);
  text += TextHeader("image", key_width);
  std::string skipped_lines;
  for (const ImageEvaluation& image : evaluation.images) {
    const std::string name = ToString(image.id);
    if (image.outcome != ImageOutcome::kScored) {
      skipped_lines += fmt::format("  {}: {}{}\n", name, OutcomeName(image.outcome),
                                   image.error.empty() ? "" : " (" + image.error + ")");
      continue;
    }
    for (size_t source = 0; source < evaluation.sources.size(); ++source) {
      const std::optional<DepthScore>& score = image.scores[source];
      if (!score) {
        text += fmt::format("{:<{}} {:<12} {:>7} (no map)\n", name, key_width,
                            evaluation.sources[source], 0);
        continue;
      }
      text += fmt::format("{:<{}} {:<12} {:>7}{}\n", name, key_width, evaluation.sources[source], 1,
                          TextFigures(Figures(score->coverage, score->metrics, score->d1)));
    }
  }
  if (!skipped_lines.empty()) text += "Not scored:\n" + skipped_lines;
  text += "\nPer sequence\n" + TextHeader("sequence", key_width) +
          TextSummaries(SummarizeBySequence(evaluation), key_width);
  text += "\nOverall (means over images)\n" + TextHeader("", key_width) +
          TextSummaries(SummarizeOverall(evaluation), key_width);
  return text;
}

nlohmann::json EvaluationJson(const DepthEvaluation& evaluation) {
  nlohmann::json json;
  json["protocol"] = evaluation.protocol;
  json["sources"] = evaluation.sources;
  json["images"] = nlohmann::json::array();
  for (const ImageEvaluation& image : evaluation.images) {
    nlohmann::json entry;
    entry["image"] = ToString(image.id);
    entry["sequence"] = image.id.sequence;
    entry["frame"] = image.id.frame;
    entry["side"] = std::string(1, SideLetter(image.id.side));
    entry["outcome"] = OutcomeName(image.outcome);
    if (!image.error.empty()) entry["error"] = image.error;
    if (image.outcome == ImageOutcome::kScored) {
      nlohmann::json scores = nlohmann::json::object();
      for (size_t source = 0; source < evaluation.sources.size(); ++source) {
        const std::optional<DepthScore>& score = image.scores[source];
        if (!score) {
          scores[evaluation.sources[source]] = nullptr;
          continue;
        }
        nlohmann::json figures = JsonFigures(Figures(score->coverage, score->metrics, score->d1));
        figures["gt_pixels"] = score->gt_pixels;
        figures["scored_pixels"] = score->scored_pixels;
        scores[evaluation.sources[source]] = std::move(figures);
      }
      entry["scores"] = std::move(scores);
    }
    json["images"].push_back(std::move(entry));
  }
  json["sequences"] = nlohmann::json::array();
  for (const GroupSummary& summary : SummarizeBySequence(evaluation)) {
    json["sequences"].push_back(JsonSummary(summary));
  }
  json["overall"] = nlohmann::json::array();
  for (const GroupSummary& summary : SummarizeOverall(evaluation)) {
    json["overall"].push_back(JsonSummary(summary));
  }
  return json;
}

std::string FormatEvaluationCsv(const DepthEvaluation& evaluation) {
  std::string csv = "level,group,source,outcome,images,scored_images,gt_pixels,scored_pixels";
  for (const char* name : kFigureNames) csv += fmt::format(",{}", name);
  csv += ",error\n";
  for (const ImageEvaluation& image : evaluation.images) {
    const std::string name = CsvField(ToString(image.id));
    if (image.outcome != ImageOutcome::kScored) {
      csv += fmt::format("image,{},,{},0,0,0,0,,,,,,,,,,{}\n", name, OutcomeName(image.outcome),
                         CsvField(image.error));
      continue;
    }
    for (size_t source = 0; source < evaluation.sources.size(); ++source) {
      const std::optional<DepthScore>& score = image.scores[source];
      const std::string& source_name = CsvField(evaluation.sources[source]);
      if (!score) {
        csv += fmt::format("image,{},{},no map,0,0,0,0,,,,,,,,,,\n", name, source_name);
        continue;
      }
      csv += fmt::format("image,{},{},scored,1,{},{},{}{},\n", name, source_name,
                         score->scored_pixels > 0 ? 1 : 0, score->gt_pixels, score->scored_pixels,
                         CsvFigures(Figures(score->coverage, score->metrics, score->d1)));
    }
  }
  const auto add_summaries = [&csv](const char* level, const std::vector<GroupSummary>& summaries) {
    for (const GroupSummary& summary : summaries) {
      csv += fmt::format("{},{},{},scored,{},{},{},{}{},\n", level, CsvField(summary.group),
                         CsvField(summary.source), summary.images, summary.scored_images,
                         summary.gt_pixels, summary.scored_pixels,
                         CsvFigures(Figures(summary.coverage, summary.metrics, summary.d1)));
    }
  };
  add_summaries("sequence", SummarizeBySequence(evaluation));
  add_summaries("overall", SummarizeOverall(evaluation));
  return csv;
}

}  // namespace depth_hints
