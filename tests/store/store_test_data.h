// Test data shared by the store tests: attributes, index rows, random and realistic hints, a
// small written store, and running a Python check with Debian's python3 (h5py, numpy).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "store/hint_encoding.h"
#include "store/hint_store.h"
#include "store/hint_store_writer.h"
#include "store/store_attributes.h"
#include "test_support.h"

namespace depth_hints::testing {

// The message of the StoreError `action` throws; fails the test when it throws nothing.
template <typename Action>
std::string StoreErrorMessage(Action action) {
  try {
    action();
  } catch (const StoreError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no StoreError thrown";
  return "";
}

inline StoreAttributes TestAttributes(int width, int height) {
  StoreAttributes attributes;
  attributes.camera = HintCamera::Reference(width, height);
  attributes.sweep = SweepConfig::Reference();
  attributes.sweep.common.p1 = 40;  // not the default, to see it survive the round trip
  attributes.sweep.common.speckle_range = 2;
  attributes.tool_version = "depth-hints 0.1.0 (test)";
  attributes.source_root = "/data/kitti_raw/ü";
  attributes.split_path = "splits/eigen_zhou/train_files.txt";
  attributes.split_sha256 = "9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08";
  attributes.holes.rule = HoleRule::kReference;  // not the default of old stores
  attributes.inverse_intrinsics = attributes.camera.WarpInverseIntrinsicsName();
  return attributes;
}

inline ImageRecord TestRecord(size_t row) {
  ImageRecord record;
  record.id.sequence =
      "2011_09_26/2011_09_26_drive_" + std::to_string(10001 + row % 7).substr(1) + "_sync";
  record.id.frame = static_cast<int>(row * 3 + 11);
  record.id.side = row % 2 == 0 ? Side::kLeft : Side::kRight;
  record.source_width = 1242;
  record.source_height = 375;
  if (row % 3 != 2) {  // a third of the rows without calibration
    record.calibration = StereoCalibration{721.5377 + static_cast<double>(row), 0.532725,
                                           0.25 * static_cast<double>(row % 4)};
  }
  return record;
}

// Uniformly random raw disparities in [1, 32767] and settings in [0, 11], with about
// `hole_fraction` of the pixels holes (0 / kHoleSetting).
inline FusedHint RandomHint(std::mt19937& rng, cv::Size size, double hole_fraction) {
  FusedHint hint{cv::Mat(size, CV_16SC1), cv::Mat(size, CV_8UC1)};
  std::uniform_int_distribution<int> raw(1, 32767), setting(0, 11);
  std::bernoulli_distribution hole(hole_fraction);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const bool is_hole = hole(rng);
      hint.disparity.at<int16_t>(y, x) = is_hole ? 0 : static_cast<int16_t>(raw(rng));
      hint.setting.at<uint8_t>(y, x) = is_hole ? kHoleSetting : static_cast<uint8_t>(setting(rng));
    }
  }
  return hint;
}

// A hint shaped like a KITTI one: disparity grows smoothly from about 4 px at the horizon to
// about 90 px at the bottom with low-frequency bumps, its 1/16 fraction is noise; the sky (top
// 30%) and 8% of the other pixels are holes; the winning setting is constant over blobs and
// random at a quarter of the pixels.
inline FusedHint RealisticHint(std::mt19937& rng, cv::Size size) {
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  cv::Mat bumps(6, 20, CV_32FC1);
  for (float& value : cv::Mat_<float>(bumps)) value = unit(rng);
  cv::resize(bumps, bumps, size, 0, 0, cv::INTER_CUBIC);
  cv::Mat blobs(10, 32, CV_8UC1);
  std::uniform_int_distribution<int> setting(0, 11), fraction(0, 15);
  for (uint8_t& value : cv::Mat_<uint8_t>(blobs)) value = static_cast<uint8_t>(setting(rng));
  cv::resize(blobs, blobs, size, 0, 0, cv::INTER_NEAREST);

  FusedHint hint{cv::Mat(size, CV_16SC1), cv::Mat(size, CV_8UC1)};
  std::bernoulli_distribution hole(0.08), random_setting(0.25);
  const int horizon = static_cast<int>(0.3 * size.height);
  for (int y = 0; y < size.height; ++y) {
    const float below = static_cast<float>(y - horizon) / static_cast<float>(size.height - horizon);
    for (int x = 0; x < size.width; ++x) {
      if (y < horizon || hole(rng)) {
        hint.disparity.at<int16_t>(y, x) = 0;
        hint.setting.at<uint8_t>(y, x) = kHoleSetting;
        continue;
      }
      const float pixels = 4.f + 80.f * below * below + 8.f * bumps.at<float>(y, x);
      hint.disparity.at<int16_t>(y, x) =
          static_cast<int16_t>(static_cast<int>(pixels) * kDisparityScale + fraction(rng));
      hint.setting.at<uint8_t>(y, x) =
          random_setting(rng) ? static_cast<uint8_t>(setting(rng)) : blobs.at<uint8_t>(y, x);
    }
  }
  return hint;
}

inline float Coverage(const FusedHint& hint) {
  return static_cast<float>(cv::countNonZero(hint.disparity > 0)) /
         static_cast<float>(hint.disparity.total());
}

// A store written through HintStoreWriter: rows with row % 5 == 3 failed, row % 7 == 6 left
// pending, the others done with random hints (30% holes).
struct TestStore {
  std::string path;
  StoreAttributes attributes;
  std::vector<ImageRecord> records;  // as the store should hold them
  std::vector<FusedHint> hints;      // empty images for rows without a hint
};

inline TestStore WriteTestStore(const std::filesystem::path& dir, cv::Size size, size_t rows,
                                unsigned seed) {
  TestStore store;
  store.path = (dir / "hints.h5").string();
  store.attributes = TestAttributes(size.width, size.height);
  for (size_t row = 0; row < rows; ++row) store.records.push_back(TestRecord(row));
  store.hints.resize(rows);
  std::mt19937 rng(seed);
  HintStoreWriter writer(store.path, store.attributes, store.records);
  for (size_t row = 0; row < rows; ++row) {
    ImageRecord& record = store.records[row];
    if (row % 5 == 3) {
      record.status = ImageStatus::kFailed;
      record.error =
          "cannot read image_03/" + FrameFileStem(record.id.frame) + ".png: no such file";
      writer.WriteFailure(row, record);
    } else if (row % 7 != 6) {
      store.hints[row] = RandomHint(rng, size, 0.3);
      record.status = ImageStatus::kDone;
      record.coverage = Coverage(store.hints[row]);
      writer.WriteHint(row, EncodeHint(store.hints[row]), record);
    }
  }
  writer.Close();
  return store;
}

// Writes a store at `path` whose rows are all done with random hints (20% holes) drawn from
// `seed`; `records` get the status and coverage the store holds.
inline void WriteAllDoneStore(const std::string& path, const StoreAttributes& attributes,
                              std::vector<ImageRecord>& records, unsigned seed) {
  HintStoreWriter writer(path, attributes, records);
  std::mt19937 rng(seed);
  for (size_t row = 0; row < records.size(); ++row) {
    const FusedHint hint =
        RandomHint(rng, {attributes.camera.width, attributes.camera.height}, 0.2);
    records[row].status = ImageStatus::kDone;
    records[row].coverage = Coverage(hint);
    writer.WriteHint(row, EncodeHint(hint), records[row]);
  }
  writer.Close();
}

inline void WriteBytes(const std::filesystem::path& path, const void* data, size_t size) {
  std::ofstream(path, std::ios::binary).write(static_cast<const char*>(data), size);
}

inline std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

// Runs `script` with SystemPython() from `dir`; returns its exit status, output in *output.
inline int RunPython(const std::filesystem::path& dir, const std::string& script,
                     std::string* output) {
  const std::filesystem::path script_path = dir / "check.py";
  std::ofstream(script_path) << script;
  return RunShell(
      "cd '" + dir.string() + "' && " + SystemPython() + " '" + script_path.string() + "'", output);
}

}  // namespace depth_hints::testing
