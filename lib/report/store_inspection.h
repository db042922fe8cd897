// Statistics of a hint store for people deciding whether to train on it: coverage, holes in the
// band no matcher can see versus elsewhere, which sweep settings win, disparity and depth
// distributions, overall and per sequence, and the worst images. One streaming pass reads one
// hint at a time; what is kept grows with the rows (a few numbers each), never with the pixels.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "store/hint_store_reader.h"
#include "store/store_attributes.h"

namespace depth_hints {

// The blind band: the columns of a hint where not every setting of `sweep` can match (SGBM gives
// no disparity in the first min_disparity + num_disparities columns), min_disparity + the
// largest num_disparities, capped at `width`; with the smallest num_disparities instead, the
// columns where none can (BlindColumns). They are the first columns of a left image and the last
// of a right one (right hints are computed on flipped images).
int BlindBandColumns(const SweepConfig& sweep, int width);
int BlindColumns(const SweepConfig& sweep, int width);

// Pixel counts summed over hints.
struct PixelCounts {
  uint64_t pixels = 0, hints = 0;
  uint64_t band_pixels = 0, band_holes = 0;    // in the blind band
  uint64_t other_pixels = 0, other_holes = 0;  // elsewhere
  std::vector<uint64_t> setting_pixels;        // [setting]: pixels it won
  std::vector<uint64_t> raw_disparity;         // [raw SGBM disparity, 1/16 px]: pixels

  void Add(const PixelCounts& other);
  double BandHoleShare() const;  // 0 when there is no such pixel
  double OtherHoleShare() const;
  double SettingShare(size_t setting) const;  // of the pixels with a hint
  // The raw disparity below which `percent` of the hints lie (0 when there is none).
  int RawDisparityPercentile(double percent) const;
  double MeanRawDisparity() const;
};

// Per-image coverage of the done images of a group.
struct CoverageSummary {
  double mean = 0, min = 0, max = 0;
  std::vector<double> percentiles;  // at kCoveragePercentiles, nearest rank
};
constexpr double kCoveragePercentiles[] = {5, 25, 50, 75, 95};

struct GroupStatistics {
  std::string name;  // "all", or a sequence
  size_t images = 0, done = 0, failed = 0, pending = 0;
  CoverageSummary coverage;
  PixelCounts counts;  // over the done images
};

// One image as the worst-image lists and the chosen-image table show it.
struct ImageScore {
  size_t row = 0;
  ImageId id;
  ImageStatus status = ImageStatus::kPending;
  std::string error;       // of a failed image
  std::string image_path;  // the base image read, relative to the source root (schema 3)
  float coverage = 0.f;
  double band_hole_share = 0, other_hole_share = 0;
};

struct InspectOptions {
  size_t worst_count = 10;          // length of each worst-image list
  std::vector<size_t> chosen_rows;  // images to score whatever their rank
};

struct StoreInspection {
  std::string path;
  StoreAttributes attributes;
  int blind_band_columns = 0;
  GroupStatistics all;
  std::vector<GroupStatistics> sequences;  // sorted by name
  std::vector<size_t> coverage_histogram;  // done images per kCoverageBins bins of [0, 1]
  // Done images per extension of the image file read (".png", ".jpg"; "" when not recorded).
  std::map<std::string, size_t> image_extensions;
  std::vector<ImageScore> lowest_coverage;       // done images, lowest first
  std::vector<ImageScore> most_holes_elsewhere;  // done images, most holes outside the band first
  std::vector<ImageScore> failed;                // the first worst_count failed images
  std::vector<ImageScore> chosen;                // InspectOptions::chosen_rows, in that order
};
constexpr int kCoverageBins = 20;

// Called after each row.
using InspectProgress = std::function<void(size_t rows_read, size_t rows)>;

// Reads every done hint of `store` once. Throws StoreError when a hint cannot be read.
StoreInspection InspectStore(const HintStoreReader& store, const std::string& path,
                             const InspectOptions& options, const InspectProgress& progress = {});

}  // namespace depth_hints
