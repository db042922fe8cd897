// Reads a hint store (schema 1, 2 or 3). Depth is in the store's camera units (the reference's
// 0.1-baseline units for KITTI), or in metres for calibrated rows (ReadMetricDepth), in the base
// view of the image (left image for 'l', right for 'r', never flipped).
// A reader object is not thread-safe; open one per thread or process (libhdf5 is not
// thread-safe), any number may read one file while nothing writes it.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/hint_camera.h"
#include "fusion/fusion.h"
#include "stereo/sweep_config.h"
#include "store/hint_store.h"

namespace depth_hints {

class HintStoreReader {
 public:
  // Opens read-only and loads the index. Throws StoreError naming the path on a missing file,
  // a file that is not a hint store, or any damage the checks every reader shares find (digests,
  // checksums, types, links, camera, row cap: OpenStore in store_open.h, and the index's own).
  // With `min_confidence` > 0, every Read* below (and ReadHint) treats a pixel whose stored
  // confidence is below it as without a hint; the store must then have /hints/confidence
  // (else StoreError saying so).
  explicit HintStoreReader(const std::string& path, int min_confidence = 0);
  ~HintStoreReader();
  HintStoreReader(const HintStoreReader&) = delete;
  HintStoreReader& operator=(const HintStoreReader&) = delete;

  const std::string& path() const;
  // All root attributes; include store/store_attributes.h to use them.
  const StoreAttributes& attributes() const;
  // The attributes most readers need, readable without store_attributes.h, so that a new root
  // attribute does not recompile them: the hint camera, the sweep, the images' root, the split
  // list (or manifest, or scanned layout) and the confidence scale (empty: no confidence).
  const HintCamera& camera() const;
  const SweepConfig& sweep() const;
  const std::string& source_root() const;
  const std::string& split_path() const;
  const std::string& confidence_scale() const;
  size_t size() const;
  // The index entry of `row` as it was when the store was opened; throws std::out_of_range.
  const ImageRecord& record(size_t row) const;
  // The row of an image, in O(1); nullopt when the store does not list it (the first row when
  // it lists the image more than once).
  std::optional<size_t> Find(const ImageId& id) const;

  // The stored hint of a row with status kDone, at the hint resolution, with its confidence when
  // the store has one. Throws StoreError naming the image and its status for any other row, when
  // its chunk is missing, or on a read failure.
  FusedHint ReadHint(size_t row) const;
  // Whether the store has /hints/confidence.
  bool HasConfidence() const;
  // The confidence (CV_8UC1, 0 = no hint, 1..255) resized as below; StoreError without one.
  cv::Mat ReadConfidence(size_t row, cv::Size size = {}) const;
  // A pixel has a hint where its raw disparity is > 0. The Read* functions below compute at the
  // hint resolution, then resize to `size` (empty: none) with nearest neighbour exactly as the
  // reference trainer does (cv::resize INTER_NEAREST). They throw StoreError as ReadHint does.

  // Hint depth as CV_32FC1: HintCamera::DepthFromRawDisparity of every pixel with a hint; 0 where
  // there is none, with the sign the reference writes: +0.0f where the winning setting found
  // disparity 0 (kZeroDisparityHole), -0.0f elsewhere.
  cv::Mat ReadDepth(size_t row, cv::Size size = {}) const;
  // Disparity in pixels of `size` (raw / 16 scaled by size.width / hint width), CV_32FC1;
  // 0 = no hint.
  cv::Mat ReadDisparity(size_t row, cv::Size size = {}) const;
  // CV_8UC1, 255 where the row has a hint (where ReadDepth is > 0), 0 elsewhere.
  cv::Mat ReadValidMask(size_t row, cv::Size size = {}) const;
  // Depth in metres from the row's calibration, CV_32FC1: fx * baseline / (d + doffs) with d the
  // hint's disparity in pixels of the source image; 0 where there is no hint. Also throws
  // StoreError naming the image when the row has no calibration.
  cv::Mat ReadMetricDepth(size_t row, cv::Size size = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace depth_hints
