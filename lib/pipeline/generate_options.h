// What a `generate` run is asked to make (generate_pipeline.h): its images, its store and how
// the hints are made. A plain value: safe to share between threads once built.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "dataset/kitti_layout.h"
#include "dataset/stereo_manifest.h"
#include "fusion/fusion_options.h"
#include "pipeline/shard.h"
#include "stereo/sgbm_sweep.h"
#include "stereo/sweep_config.h"
#include "store/hint_encoding.h"

namespace depth_hints {

// Which images of a stereo pair get a hint.
enum class SideChoice { kLeft, kRight, kBoth };

// The images come from exactly one of: a KITTI raw tree and a split list (kitti_root and
// split_path), a CSV manifest (manifest_path), or a layout scanned under layout_root
// (kitti-2015, middlebury-2014). Bad manifest lines become failed rows, as bad split lines do.
struct GenerateOptions {
  std::string kitti_root;
  std::string split_path;
  std::string manifest_path;
  std::optional<StereoLayout> layout;  // scanned layouts only: kitti-raw is kitti_root + split
  std::string layout_root;
  SideChoice sides = SideChoice::kBoth;  // of each pair of a manifest or scanned layout
  ImageExtension image_extension = ImageExtension::kAuto;  // kitti-raw: which files to read
  std::string out_path;        // the store (for a shard: see ShardStorePath)
  std::optional<Shard> shard;  // set: make only this shard of the split list
  bool restart = false;        // make everything again: no resuming, no keeping the store
  bool overwrite = false;      // replace a summary JSON at the store's that generate did not write
  // Make the failed rows of a complete store of this job again, keeping its done rows (a
  // journal of the job is resumed as always: its failed rows are made again anyway).
  bool retry_failed = false;
  // Leave out the lines whose images are not there at all (ImagesMissing: a frame not downloaded
  // yet) instead of failing them: a store of the present frames; SkippedListPath lists the lines
  // left out. Not with a shard (shards would disagree on their rows when files arrive).
  bool skip_missing = false;
  cv::Size hint_size{1024, 320};
  // Hints at the images' own size instead of hint_size: that of the first pair, which every
  // image must have (an image of another size fails, naming both sizes).
  bool native_size = false;
  SweepConfig sweep = SweepConfig::Reference();
  FusionOptions fusion;  // the hole rule, and whether the store keeps the confidence
  // > 0: the left-right cross-check with this tolerance in pixels (fusion/cross_check.h), for
  // every row whose pair's other side is a row of the job too (of the whole split, for a
  // shard); needed by HoleRule::kCrossCheck.
  float cross_check_pixels = 0;
  // --extra-candidates: a folder of one more candidate per image (pipeline/extra_candidate.h);
  // empty: the sweep's candidates alone.
  std::string extra_candidates;
  bool no_sweep = false;  // --no-sweep: the extra candidate alone (needs extra_candidates)
  MatcherKind matcher = kDefaultMatcher;  // both give the same bits; native is faster
  // Scale the sweep's disparity counts by hint width / 1024 (the width the reference sweep is
  // made for), rounded to multiples of 16; for a sweep that was not given explicitly.
  bool scale_sweep = false;
  int threads = 0;          // 0: all cores
  int pairs_in_flight = 0;  // stereo pairs in memory at once; 0: 2 per thread
  int deflate_level = kDefaultDeflateLevel;
  StoreCodec codec = StoreCodec::kDeflate;  // how the store's chunks are compressed
  std::string tool_version;
};

}  // namespace depth_hints
