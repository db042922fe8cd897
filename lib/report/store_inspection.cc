#include "report/store_inspection.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>

#include "store/store_attributes.h"

namespace depth_hints {
namespace {

double Share(uint64_t part, uint64_t whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

// Nearest-rank percentile of sorted values.
double SortedPercentile(const std::vector<float>& sorted, double percent) {
  const size_t rank = static_cast<size_t>(std::ceil(percent / 100.0 * sorted.size()));
  return sorted[std::clamp<size_t>(rank, 1, sorted.size()) - 1];
}

CoverageSummary SummariseCoverage(std::vector<float> coverage) {
  CoverageSummary summary;
  if (coverage.empty()) return summary;
  std::sort(coverage.begin(), coverage.end());
  summary.mean = std::accumulate(coverage.begin(), coverage.end(), 0.0) / coverage.size();
  summary.min = coverage.front();
  summary.max = coverage.back();
  for (const double percent : kCoveragePercentiles) {
    summary.percentiles.push_back(SortedPercentile(coverage, percent));
  }
  return summary;
}

// Bins for every raw disparity the sweep can output: SGBM's stay below
// (min_disparity + num_disparities) * 16 (a larger one goes to the last bin).
size_t RawDisparityBins(const SweepConfig& sweep) {
  int widest = 0;
  for (const SweepSetting& setting : sweep.settings) {
    widest = std::max(widest, setting.num_disparities);
  }
  return static_cast<size_t>(std::max(1, sweep.common.min_disparity + widest)) * kDisparityScale;
}

// Counts one hint into `counts` (sized for the store), which it resets first.
void CountHint(const FusedHint& hint, Side side, int band_columns, PixelCounts* counts) {
  std::fill(counts->setting_pixels.begin(), counts->setting_pixels.end(), 0);
  std::fill(counts->raw_disparity.begin(), counts->raw_disparity.end(), 0);
  const int width = hint.disparity.cols;
  const int band_begin = side == Side::kLeft ? 0 : width - band_columns;
  const int band_end = band_begin + band_columns;
  const size_t settings = counts->setting_pixels.size();
  const int max_raw = static_cast<int>(counts->raw_disparity.size()) - 1;
  uint64_t hints = 0, band_hints = 0;
  for (int y = 0; y < hint.disparity.rows; ++y) {
    const int16_t* disparity = hint.disparity.ptr<int16_t>(y);
    const uint8_t* setting = hint.setting.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      if (disparity[x] <= 0) continue;
      ++hints;
      band_hints += x >= band_begin && x < band_end;
      if (setting[x] < settings) ++counts->setting_pixels[setting[x]];
      ++counts->raw_disparity[std::min<int>(disparity[x], max_raw)];
    }
  }
  counts->pixels = hint.disparity.total();
  counts->hints = hints;
  counts->band_pixels = static_cast<uint64_t>(band_columns) * hint.disparity.rows;
  counts->band_holes = counts->band_pixels - band_hints;
  counts->other_pixels = counts->pixels - counts->band_pixels;
  counts->other_holes = counts->other_pixels - (hints - band_hints);
}

// The `capacity` first images under `before` of those offered, kept in a heap whose front is
// the one to drop next, so that memory does not grow with the store.
template <typename Before>
class WorstImages {
 public:
  WorstImages(size_t capacity, Before before) : capacity_(capacity), before_(before) {}

  void Offer(const ImageScore& score) {
    if (capacity_ == 0) return;
    if (heap_.size() < capacity_) {
      heap_.push_back(score);
      std::push_heap(heap_.begin(), heap_.end(), before_);
    } else if (before_(score, heap_.front())) {
      std::pop_heap(heap_.begin(), heap_.end(), before_);
      heap_.back() = score;
      std::push_heap(heap_.begin(), heap_.end(), before_);
    }
  }

  // The kept images, the first under `before` first.
  std::vector<ImageScore> Take() {
    std::sort_heap(heap_.begin(), heap_.end(), before_);
    return std::move(heap_);
  }

 private:
  size_t capacity_;
  Before before_;
  std::vector<ImageScore> heap_;
};

bool LowerCoverage(const ImageScore& a, const ImageScore& b) {
  return a.coverage != b.coverage ? a.coverage < b.coverage : a.row < b.row;
}

bool MoreHolesElsewhere(const ImageScore& a, const ImageScore& b) {
  return a.other_hole_share != b.other_hole_share ? a.other_hole_share > b.other_hole_share
                                                  : a.row < b.row;
}

}  // namespace

int BlindBandColumns(const SweepConfig& sweep, int width) {
  int widest = 0;
  for (const SweepSetting& setting : sweep.settings) {
    widest = std::max(widest, setting.num_disparities);
  }
  return std::clamp(sweep.common.min_disparity + widest, 0, width);
}

int BlindColumns(const SweepConfig& sweep, int width) {
  if (sweep.settings.empty()) return 0;
  int narrowest = sweep.settings.front().num_disparities;
  for (const SweepSetting& setting : sweep.settings) {
    narrowest = std::min(narrowest, setting.num_disparities);
  }
  return std::clamp(sweep.common.min_disparity + narrowest, 0, width);
}

void PixelCounts::Add(const PixelCounts& other) {
  pixels += other.pixels;
  hints += other.hints;
  band_pixels += other.band_pixels;
  band_holes += other.band_holes;
  other_pixels += other.other_pixels;
  other_holes += other.other_holes;
  setting_pixels.resize(std::max(setting_pixels.size(), other.setting_pixels.size()), 0);
  for (size_t k = 0; k < other.setting_pixels.size(); ++k) {
    setting_pixels[k] += other.setting_pixels[k];
  }
  raw_disparity.resize(std::max(raw_disparity.size(), other.raw_disparity.size()), 0);
  for (size_t d = 0; d < other.raw_disparity.size(); ++d)
    raw_disparity[d] += other.raw_disparity[d];
}

double PixelCounts::BandHoleShare() const { return Share(band_holes, band_pixels); }

double PixelCounts::OtherHoleShare() const { return Share(other_holes, other_pixels); }

double PixelCounts::SettingShare(size_t setting) const {
  return setting < setting_pixels.size() ? Share(setting_pixels[setting], hints) : 0.0;
}

int PixelCounts::RawDisparityPercentile(double percent) const {
  if (hints == 0) return 0;
  const uint64_t rank = std::max<uint64_t>(
      1, static_cast<uint64_t>(std::ceil(percent / 100.0 * static_cast<double>(hints))));
  uint64_t seen = 0;
  for (size_t d = 0; d < raw_disparity.size(); ++d) {
    seen += raw_disparity[d];
    if (seen >= rank) return static_cast<int>(d);
  }
  return static_cast<int>(raw_disparity.size()) - 1;
}

double PixelCounts::MeanRawDisparity() const {
  double sum = 0;
  for (size_t d = 0; d < raw_disparity.size(); ++d)
    sum += static_cast<double>(d) * raw_disparity[d];
  return hints > 0 ? sum / static_cast<double>(hints) : 0.0;
}

StoreInspection InspectStore(const HintStoreReader& store, const std::string& path,
                             const InspectOptions& options, const InspectProgress& progress) {
  StoreInspection inspection;
  inspection.path = path;
  inspection.attributes = store.attributes();
  const StoreAttributes& attributes = inspection.attributes;
  const int width = attributes.camera.width;
  inspection.blind_band_columns = BlindBandColumns(attributes.sweep, width);

  PixelCounts image_counts;
  image_counts.setting_pixels.assign(attributes.sweep.settings.size(), 0);
  image_counts.raw_disparity.assign(RawDisparityBins(attributes.sweep), 0);
  const PixelCounts no_counts = image_counts;
  inspection.all.name = "all";
  inspection.all.counts = no_counts;

  std::map<std::string, GroupStatistics> sequences;
  std::map<std::string, std::vector<float>> sequence_coverage;
  std::vector<float> all_coverage;
  WorstImages lowest_coverage(options.worst_count, LowerCoverage);
  WorstImages most_holes_elsewhere(options.worst_count, MoreHolesElsewhere);
  std::vector<ImageScore> chosen(options.chosen_rows.size());
  inspection.coverage_histogram.assign(kCoverageBins, 0);

  for (size_t row = 0; row < store.size(); ++row) {
    const ImageRecord& record = store.record(row);
    GroupStatistics& sequence = sequences[record.id.sequence];
    if (sequence.name.empty()) {
      sequence.name = record.id.sequence;
      sequence.counts = no_counts;
    }
    ImageScore score;
    score.row = row;
    score.id = record.id;
    score.status = record.status;
    score.error = record.error;
    score.image_path = record.image_path;
    score.coverage = record.coverage;
    for (GroupStatistics* group : {&inspection.all, &sequence}) {
      ++group->images;
      group->done += record.status == ImageStatus::kDone;
      group->failed += record.status == ImageStatus::kFailed;
      group->pending += record.status == ImageStatus::kPending;
    }
    if (record.status == ImageStatus::kDone) {
      CountHint(store.ReadHint(row), record.id.side, inspection.blind_band_columns, &image_counts);
      inspection.all.counts.Add(image_counts);
      sequence.counts.Add(image_counts);
      score.band_hole_share = image_counts.BandHoleShare();
      score.other_hole_share = image_counts.OtherHoleShare();
      all_coverage.push_back(record.coverage);
      ++inspection.image_extensions[std::filesystem::path(record.image_path).extension().string()];
      sequence_coverage[record.id.sequence].push_back(record.coverage);
      const int bin = static_cast<int>(record.coverage * kCoverageBins);
      ++inspection.coverage_histogram[std::clamp(bin, 0, kCoverageBins - 1)];
      lowest_coverage.Offer(score);
      most_holes_elsewhere.Offer(score);
    } else if (record.status == ImageStatus::kFailed &&
               inspection.failed.size() < options.worst_count) {
      inspection.failed.push_back(score);
    }
    for (size_t k = 0; k < options.chosen_rows.size(); ++k) {
      if (options.chosen_rows[k] == row) chosen[k] = score;
    }
    if (progress) progress(row + 1, store.size());
  }

  inspection.all.coverage = SummariseCoverage(std::move(all_coverage));
  for (auto& [name, group] : sequences) {
    group.coverage = SummariseCoverage(std::move(sequence_coverage[name]));
    inspection.sequences.push_back(std::move(group));
  }
  inspection.lowest_coverage = lowest_coverage.Take();
  inspection.most_holes_elsewhere = most_holes_elsewhere.Take();
  inspection.chosen = std::move(chosen);
  return inspection;
}

}  // namespace depth_hints
