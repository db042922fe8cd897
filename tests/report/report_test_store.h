// A tiny hint store whose statistics are known by construction, for the report tests.
#pragma once

#include <filesystem>
#include <string>

#include "store/hint_encoding.h"
#include "store/hint_store_writer.h"
#include "test_support.h"

namespace depth_hints::testing {

// 64x8 hints, sweep {1x16, 3x32}: the blind band is 32 columns, the first 16 are seen by none.
//   row 0  A 0 l  done: holes in the band (x < 32) and at (0, 40); raw 64 / setting 0 for
//                 x < 48, raw 128 / setting 1 beyond
//   row 1  A 0 r  done: holes in the band (x >= 32, right image), raw 32 / setting 1 elsewhere
//   row 2  B 5 l  failed ("input missing")
//   row 3  B 6 l  done: raw 16 / setting 0 everywhere, the band included
//   row 4  B 7 l  pending
constexpr int kTestWidth = 64, kTestHeight = 8;
constexpr char kSequenceA[] = "2011_09_26/2011_09_26_drive_0001_sync";
constexpr char kSequenceB[] = "2011_09_26/2011_09_26_drive_0002_sync";

inline FusedHint TestHint(size_t row) {
  FusedHint hint{cv::Mat(kTestHeight, kTestWidth, CV_16SC1, cv::Scalar(0)),
                 cv::Mat(kTestHeight, kTestWidth, CV_8UC1, cv::Scalar(kHoleSetting))};
  for (int y = 0; y < kTestHeight; ++y) {
    for (int x = 0; x < kTestWidth; ++x) {
      int raw = 0, setting = kHoleSetting;
      if (row == 0 && x >= 32 && !(y == 0 && x == 40)) {
        raw = x < 48 ? 64 : 128;
        setting = x < 48 ? 0 : 1;
      } else if (row == 1 && x < 32) {
        raw = 32;
        setting = 1;
      } else if (row == 3) {
        raw = 16;
        setting = 0;
      }
      hint.disparity.at<int16_t>(y, x) = static_cast<int16_t>(raw);
      hint.setting.at<uint8_t>(y, x) = static_cast<uint8_t>(setting);
    }
  }
  hint.coverage = cv::countNonZero(hint.disparity) / static_cast<double>(hint.disparity.total());
  return hint;
}

inline ImageRecord TestStoreRecord(size_t row) {
  const char* sequences[] = {kSequenceA, kSequenceA, kSequenceB, kSequenceB, kSequenceB};
  const int frames[] = {0, 0, 5, 6, 7};
  ImageRecord record;
  record.id = {sequences[row], frames[row], row == 1 ? Side::kRight : Side::kLeft};
  record.source_width = 128;
  record.source_height = 16;
  return record;
}

inline StoreAttributes TestStoreAttributes(const std::string& source_root) {
  StoreAttributes attributes;
  attributes.camera = HintCamera::Reference(kTestWidth, kTestHeight);
  attributes.sweep.settings = {{1, 16}, {3, 32}};
  attributes.tool_version = "test";
  attributes.source_root = source_root;
  attributes.split_path = "split.txt";
  attributes.split_sha256 = std::string(64, 'a');
  return attributes;
}

// TestHint(row) with a confidence: 0 where there is no hint, else 1 + 4 x (column).
inline FusedHint TestHintWithConfidence(size_t row) {
  FusedHint hint = TestHint(row);
  hint.confidence = cv::Mat(kTestHeight, kTestWidth, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < kTestHeight; ++y) {
    for (int x = 0; x < kTestWidth; ++x) {
      if (hint.disparity.at<int16_t>(y, x) > 0) hint.confidence.at<uint8_t>(y, x) = 1 + 4 * x;
    }
  }
  return hint;
}
constexpr char kTestConfidenceScale[] = "test: 1 + 4 x column";

// Writes the store described above to `path`; with `confidence`, the hints of
// TestHintWithConfidence and the confidence scale kTestConfidenceScale.
inline void WriteTestStore(const std::filesystem::path& path, const std::string& source_root,
                           bool confidence = false) {
  std::vector<ImageRecord> rows;
  for (size_t row = 0; row < 5; ++row) rows.push_back(TestStoreRecord(row));
  StoreAttributes attributes = TestStoreAttributes(source_root);
  if (confidence) attributes.confidence_scale = kTestConfidenceScale;
  HintStoreWriter writer(path.string(), attributes, rows);
  for (const size_t row : {0, 1, 3}) {
    const FusedHint hint = confidence ? TestHintWithConfidence(row) : TestHint(row);
    ImageRecord record = rows[row];
    record.coverage = static_cast<float>(hint.coverage);
    writer.WriteHint(row, EncodeHint(hint), record);
  }
  ImageRecord failed = rows[2];
  failed.error = "input missing";
  writer.WriteFailure(2, failed);
  writer.Close();
}

}  // namespace depth_hints::testing
