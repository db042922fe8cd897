#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <random>

#include "store/hint_encoding.h"
#include "store/hint_store_reader.h"
#include "store/hint_store_writer.h"
#include "store/store_attributes.h"
#include "store_test_data.h"

namespace depth_hints::testing {
namespace {

void ExpectSameAttributes(const StoreAttributes& expected, const StoreAttributes& actual) {
  EXPECT_EQ(actual.camera.width, expected.camera.width);
  EXPECT_EQ(actual.camera.height, expected.camera.height);
  // Bitwise: the floats must come back exactly.
  EXPECT_EQ(std::memcmp(&actual.camera.fx, &expected.camera.fx, sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(&actual.camera.fy, &expected.camera.fy, sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(&actual.camera.cx, &expected.camera.cx, sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(&actual.camera.cy, &expected.camera.cy, sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(&actual.camera.baseline, &expected.camera.baseline, sizeof(float)), 0);
  EXPECT_EQ(FormatSweepSettings(actual.sweep.settings),
            FormatSweepSettings(expected.sweep.settings));
  const SgbmCommonParams& a = actual.sweep.common;
  const SgbmCommonParams& e = expected.sweep.common;
  EXPECT_EQ(a.min_disparity, e.min_disparity);
  EXPECT_EQ(a.p1, e.p1);
  EXPECT_EQ(a.p2, e.p2);
  EXPECT_EQ(a.disp12_max_diff, e.disp12_max_diff);
  EXPECT_EQ(a.pre_filter_cap, e.pre_filter_cap);
  EXPECT_EQ(a.uniqueness_ratio, e.uniqueness_ratio);
  EXPECT_EQ(a.speckle_window_size, e.speckle_window_size);
  EXPECT_EQ(a.speckle_range, e.speckle_range);
  EXPECT_EQ(actual.tool_version, expected.tool_version);
  EXPECT_EQ(actual.source_root, expected.source_root);
  EXPECT_EQ(actual.split_path, expected.split_path);
  EXPECT_EQ(actual.split_sha256, expected.split_sha256);
}

void ExpectSameRecord(const ImageRecord& expected, const ImageRecord& actual, size_t row) {
  SCOPED_TRACE("row " + std::to_string(row));
  EXPECT_EQ(actual.id, expected.id);
  EXPECT_EQ(actual.source_width, expected.source_width);
  EXPECT_EQ(actual.source_height, expected.source_height);
  EXPECT_EQ(actual.coverage, expected.coverage);
  EXPECT_EQ(actual.status, expected.status);
  EXPECT_EQ(actual.error, expected.error);
  ASSERT_EQ(actual.calibration.has_value(), expected.calibration.has_value());
  if (expected.calibration) {  // stored as float32
    EXPECT_EQ(actual.calibration->fx, static_cast<float>(expected.calibration->fx));
    EXPECT_EQ(actual.calibration->baseline, static_cast<float>(expected.calibration->baseline));
    EXPECT_EQ(actual.calibration->doffs, static_cast<float>(expected.calibration->doffs));
  }
}

bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

TEST(HintStoreTest, AttributesRoundTrip) {
  const auto dir = MakeScratchDir("attributes");
  const TestStore store = WriteTestStore(dir, {40, 16}, 3, 1);
  const HintStoreReader reader(store.path);
  ExpectSameAttributes(store.attributes, reader.attributes());
}

TEST(HintStoreTest, HintsAndFailuresRoundTrip) {
  const auto dir = MakeScratchDir("round_trip");
  const TestStore store = WriteTestStore(dir, {96, 40}, 71, 2);
  const HintStoreReader reader(store.path);
  ASSERT_EQ(reader.size(), store.records.size());
  for (size_t row = 0; row < reader.size(); ++row) {
    ExpectSameRecord(store.records[row], reader.record(row), row);
    if (store.records[row].status == ImageStatus::kDone) {
      const FusedHint hint = reader.ReadHint(row);
      EXPECT_TRUE(SameImage(hint.disparity, store.hints[row].disparity)) << "row " << row;
      EXPECT_TRUE(SameImage(hint.setting, store.hints[row].setting)) << "row " << row;
    } else {
      const std::string message = StoreErrorMessage([&] { reader.ReadHint(row); });
      EXPECT_NE(message.find(store.path), std::string::npos) << message;
      EXPECT_NE(message.find(ToString(store.records[row].id)), std::string::npos) << message;
      const bool failed = store.records[row].status == ImageStatus::kFailed;
      EXPECT_NE(message.find(failed ? "failed" : "pending"), std::string::npos) << message;
      if (failed) {
        EXPECT_NE(message.find(store.records[row].error), std::string::npos) << message;
      }
    }
  }
}

TEST(HintStoreTest, FindsEveryRowAndNothingElse) {
  const auto dir = MakeScratchDir("find");
  const TestStore store = WriteTestStore(dir, {16, 8}, 50, 3);
  const HintStoreReader reader(store.path);
  for (size_t row = 0; row < store.records.size(); ++row) {
    EXPECT_EQ(reader.Find(store.records[row].id), row);
  }
  ImageId other_side = store.records[0].id;
  other_side.side = OtherSide(other_side.side);
  ImageId other_frame = store.records[0].id;
  other_frame.frame += 1;
  ImageId other_sequence = store.records[0].id;
  other_sequence.sequence += "x";
  EXPECT_EQ(reader.Find(other_side), std::nullopt);
  EXPECT_EQ(reader.Find(other_frame), std::nullopt);
  EXPECT_EQ(reader.Find(other_sequence), std::nullopt);
}

TEST(HintStoreTest, DepthDisparityAndMaskFollowTheCameraAndNearestResize) {
  const auto dir = MakeScratchDir("depth");
  const cv::Size hint_size(1024, 320);
  const TestStore store = WriteTestStore(dir, hint_size, 1, 4);
  const HintStoreReader reader(store.path);
  const HintCamera& camera = reader.camera();
  const cv::Mat& raw = store.hints[0].disparity;

  cv::Mat expected_depth(hint_size, CV_32FC1), expected_disparity(hint_size, CV_32FC1);
  for (int y = 0; y < raw.rows; ++y) {
    for (int x = 0; x < raw.cols; ++x) {
      const int16_t value = raw.at<int16_t>(y, x);
      // No hint: the reference's zero, +0.0 for a hole whose winner found disparity 0, else -0.0.
      expected_depth.at<float>(y, x) = value > 0 ? camera.DepthFromRawDisparity(value)
                                       : value == kZeroDisparityHole ? 0.f
                                                                     : -0.f;
      expected_disparity.at<float>(y, x) = value > 0 ? value / 16.f : 0.f;
    }
  }
  const cv::Mat depth = reader.ReadDepth(0);
  ASSERT_TRUE(SameImage(depth, expected_depth));
  for (int y = 0; y < raw.rows; ++y) {
    for (int x = 0; x < raw.cols; ++x) {
      const float value = depth.at<float>(y, x);
      ASSERT_EQ(value > 0.f, raw.at<int16_t>(y, x) > 0);
      const int16_t stored = raw.at<int16_t>(y, x);
      ASSERT_EQ(std::signbit(value), stored <= 0 && stored != kZeroDisparityHole)
          << "a hole's zero has the reference's sign";
    }
  }
  ASSERT_TRUE(SameImage(reader.ReadDisparity(0), expected_disparity));

  for (const cv::Size size : {cv::Size(640, 192), cv::Size(320, 96)}) {
    SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height));
    cv::Mat resized_depth, resized_disparity;
    cv::resize(expected_depth, resized_depth, size, 0, 0, cv::INTER_NEAREST);
    cv::resize(expected_disparity, resized_disparity, size, 0, 0, cv::INTER_NEAREST);
    resized_disparity *= static_cast<float>(size.width) / static_cast<float>(hint_size.width);
    const cv::Mat depth_at_size = reader.ReadDepth(0, size);
    EXPECT_TRUE(SameImage(depth_at_size, resized_depth));
    EXPECT_TRUE(SameImage(reader.ReadDisparity(0, size), resized_disparity));
    const cv::Mat mask = reader.ReadValidMask(0, size);
    EXPECT_EQ(mask.type(), CV_8UC1);
    EXPECT_TRUE(SameImage(mask, depth_at_size > 0));
    EXPECT_EQ(cv::countNonZero(mask == 0) + cv::countNonZero(mask == 255),
              static_cast<int>(mask.total()));
  }
}

TEST(HintStoreTest, WriterRejectsWrongSizeAndRow) {
  const auto dir = MakeScratchDir("writer_checks");
  const std::string path = (dir / "hints.h5").string();
  HintStoreWriter writer(path, TestAttributes(32, 16), {TestRecord(0)});
  std::mt19937 rng(5);
  const EncodedHint wrong_size = EncodeHint(RandomHint(rng, {16, 16}, 0.1));
  const EncodedHint right_size = EncodeHint(RandomHint(rng, {32, 16}, 0.1));
  const std::string size_message =
      StoreErrorMessage([&] { writer.WriteHint(0, wrong_size, TestRecord(0)); });
  EXPECT_NE(size_message.find("16x16"), std::string::npos) << size_message;
  const std::string row_message =
      StoreErrorMessage([&] { writer.WriteHint(1, right_size, TestRecord(0)); });
  EXPECT_NE(row_message.find("out of range"), std::string::npos) << row_message;
  EXPECT_NE(StoreErrorMessage([&] { writer.WriteFailure(7, TestRecord(0)); }).find(path),
            std::string::npos);
  const std::string id_message =
      StoreErrorMessage([&] { writer.WriteHint(0, right_size, TestRecord(1)); });
  EXPECT_NE(id_message.find("holds image " + ToString(TestRecord(0).id)), std::string::npos)
      << id_message;
  writer.WriteHint(0, right_size, TestRecord(0));
  writer.Close();
  EXPECT_EQ(HintStoreReader(path).record(0).status, ImageStatus::kDone);
}

TEST(HintStoreTest, ARewrittenRowKeepsOnlyItsLastOutcome) {
  const auto dir = MakeScratchDir("rewrite");
  const std::string path = (dir / "hints.h5").string();
  HintStoreWriter writer(path, TestAttributes(32, 16), {TestRecord(0), TestRecord(1)});
  std::mt19937 rng(9);
  const FusedHint hint = RandomHint(rng, {32, 16}, 0.2);
  ImageRecord failed = TestRecord(0);
  failed.error = "stereo failed";
  writer.WriteFailure(0, failed);
  writer.WriteHint(0, EncodeHint(hint), TestRecord(0));
  writer.WriteHint(1, EncodeHint(hint), TestRecord(1));
  failed.id = TestRecord(1).id;
  writer.WriteFailure(1, failed);
  writer.Close();
  const HintStoreReader reader(path);
  EXPECT_EQ(reader.record(0).status, ImageStatus::kDone);
  EXPECT_EQ(reader.record(0).error, "");
  EXPECT_TRUE(SameImage(reader.ReadHint(0).disparity, hint.disparity));
  EXPECT_EQ(reader.record(1).status, ImageStatus::kFailed);
  EXPECT_EQ(reader.record(1).error, "stereo failed");
}

TEST(HintStoreTest, PreallocatedStoreOfAFullSplitTakesNoHintSpace) {
  const auto dir = MakeScratchDir("preallocated");
  const std::string path = (dir / "hints.h5").string();
  constexpr size_t kRows = 47000;
  std::vector<ImageRecord> records;
  for (size_t row = 0; row < kRows; ++row) records.push_back(TestRecord(row));
  HintStoreWriter(path, TestAttributes(1024, 320), records).Close();
  const auto bytes = std::filesystem::file_size(path);
  std::cout << "[ INFO     ] empty store of " << kRows << " rows of 1024x320: " << bytes
            << " bytes (" << bytes / kRows << " per row, index only)\n";
  EXPECT_LT(bytes, 200 * kRows);  // 2 x 655 KB per image if hint chunks were allocated
  const HintStoreReader reader(path);
  EXPECT_EQ(reader.size(), kRows);
  EXPECT_EQ(reader.Find(records.back().id), kRows - 1);
}

TEST(HintStoreTest, ErrorsNameTheFileAndTheReason) {
  const auto dir = MakeScratchDir("errors");
  const std::string unwritable = (dir / "no_such_dir" / "hints.h5").string();
  const std::string create_message = StoreErrorMessage(
      [&] { HintStoreWriter(unwritable, TestAttributes(32, 16), {TestRecord(0)}); });
  EXPECT_NE(create_message.find(unwritable), std::string::npos) << create_message;
  EXPECT_NE(create_message.find("No such file or directory"), std::string::npos) << create_message;

  const std::string missing = (dir / "missing.h5").string();
  const std::string missing_message = StoreErrorMessage([&] { HintStoreReader{missing}; });
  EXPECT_NE(missing_message.find(missing), std::string::npos) << missing_message;
  EXPECT_NE(missing_message.find("No such file or directory"), std::string::npos)
      << missing_message;

  const std::string text_file = (dir / "not_hdf5.h5").string();
  WriteBytes(text_file, "hello, not an HDF5 file\n", 24);
  const std::string text_message = StoreErrorMessage([&] { HintStoreReader{text_file}; });
  EXPECT_NE(text_message.find(text_file), std::string::npos) << text_message;
  EXPECT_NE(text_message.find("signature"), std::string::npos) << text_message;
}

TEST(HintStoreTest, FullDiskIsAStoreError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string message = StoreErrorMessage([] {
    HintStoreWriter writer("/dev/full", TestAttributes(32, 16), {TestRecord(0)});
    std::mt19937 rng(6);
    writer.WriteHint(0, EncodeHint(RandomHint(rng, {32, 16}, 0.1)), TestRecord(0));
    writer.Close();
  });
  EXPECT_NE(message.find("/dev/full"), std::string::npos) << message;
  EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
}

TEST(HintStoreTest, ReaderRejectsOtherHdf5FilesAndSchemaVersions) {
  const auto dir = MakeScratchDir("schema");
  const TestStore store = WriteTestStore(dir, {16, 8}, 2, 7);
  std::string output;
  ASSERT_EQ(RunPython(dir, R"(
import h5py, numpy as np
h5py.File('plain.h5', 'w').create_dataset('x', data=np.arange(3))
with h5py.File('hints.h5', 'r+') as f:
    f.attrs['schema_version'] = np.int32(5)
)",
                      &output),
            0)
      << output;

  const std::string plain = (dir / "plain.h5").string();
  const std::string plain_message = StoreErrorMessage([&] { HintStoreReader{plain}; });
  EXPECT_NE(plain_message.find(plain), std::string::npos) << plain_message;
  EXPECT_NE(plain_message.find("not a hint store"), std::string::npos) << plain_message;

  const std::string version_message = StoreErrorMessage([&] { HintStoreReader{store.path}; });
  EXPECT_NE(version_message.find(store.path), std::string::npos) << version_message;
  EXPECT_NE(version_message.find("schema_version 5"), std::string::npos) << version_message;
}

TEST(HintStoreTest, ReadsSchema1StoresWithoutCalibration) {
  const auto dir = MakeScratchDir("schema1");
  const TestStore store = WriteTestStore(dir, {16, 8}, 4, 9);
  std::string output;
  ASSERT_EQ(RunPython(dir, R"(
import h5py, numpy as np
with h5py.File('hints.h5', 'r+') as f:
    del f.attrs['attributes_sha256']  # schema 1 had no digest
    f.attrs['schema_version'] = np.int32(1)
    for name in ('fx', 'baseline', 'doffs'):
        del f['index'][name]
)",
                      &output),
            0)
      << output;
  const HintStoreReader reader(store.path);
  ASSERT_EQ(reader.size(), 4u);
  for (size_t row = 0; row < reader.size(); ++row) {
    EXPECT_EQ(reader.record(row).id, store.records[row].id);
    EXPECT_FALSE(reader.record(row).calibration) << row;
  }
  EXPECT_TRUE(SameImage(reader.ReadHint(0).disparity, store.hints[0].disparity));
  const std::string message = StoreErrorMessage([&] { reader.ReadMetricDepth(0); });
  EXPECT_NE(message.find("has no calibration"), std::string::npos) << message;
  // Before schema 3 holes never won and the inverse intrinsics were exact.
  EXPECT_EQ(reader.attributes().holes.rule, HoleRule::kNeverWin);
  EXPECT_EQ(reader.attributes().inverse_intrinsics, "exact");
}

TEST(HintStoreTest, Schema3AttributesRoundTripAndAnUnknownHoleRuleIsRefused) {
  const auto dir = MakeScratchDir("schema3");
  const TestStore store = WriteTestStore(dir, {16, 8}, 2, 11);
  EXPECT_EQ(HintStoreReader(store.path).attributes().holes.rule, store.attributes.holes.rule);
  std::string output;
  ASSERT_EQ(RunPython(dir, R"(
import h5py
with h5py.File('hints.h5', 'r+') as f:
    assert f.attrs['hole_rule'] in ('reference', 'never-win'), f.attrs['hole_rule']
    f.attrs['hole_rule'] = 'sometimes'
)",
                      &output),
            0)
      << output;
  const std::string message = StoreErrorMessage([&] { HintStoreReader{store.path}; });
  EXPECT_NE(message.find("unknown hole_rule 'sometimes'"), std::string::npos) << message;
}

TEST(HintStoreTest, MetricDepthFromTheRowsCalibrationAtTheSourceSize) {
  const auto dir = MakeScratchDir("metric");
  const cv::Size hint_size(1024, 320);
  const TestStore store = WriteTestStore(dir, hint_size, 3, 10);  // all done, row 2 uncalibrated
  const HintStoreReader reader(store.path);
  const ImageRecord& record = reader.record(1);  // calibrated, doffs 0.25
  ASSERT_TRUE(record.calibration);
  const StereoCalibration& calibration = *record.calibration;
  ASSERT_GT(calibration.doffs, 0.0);
  const cv::Mat& raw = store.hints[1].disparity;
  const cv::Mat metric = reader.ReadMetricDepth(1);
  const double to_source = record.source_width / (16.0 * hint_size.width);
  for (int y = 0; y < raw.rows; ++y) {
    for (int x = 0; x < raw.cols; ++x) {
      const int16_t value = raw.at<int16_t>(y, x);
      const float expected = value > 0 ? static_cast<float>(calibration.fx * calibration.baseline /
                                                            (value * to_source + calibration.doffs))
                                       : 0.f;
      ASSERT_EQ(metric.at<float>(y, x), expected) << x << "," << y;
    }
  }
  const cv::Size size(640, 192);
  cv::Mat expected_at_size;
  cv::resize(metric, expected_at_size, size, 0, 0, cv::INTER_NEAREST);
  EXPECT_TRUE(SameImage(reader.ReadMetricDepth(1, size), expected_at_size));
  EXPECT_FALSE(reader.record(2).calibration);
  EXPECT_NE(StoreErrorMessage([&] { reader.ReadMetricDepth(2); }).find("no calibration"),
            std::string::npos);
}

TEST(HintStoreTest, H5dumpReadsTheLayout) {
  const auto dir = MakeScratchDir("h5dump");
  const TestStore store = WriteTestStore(dir, {64, 24}, 4, 8);
  std::string output;
  ASSERT_EQ(RunShell("h5dump -H -p '" + store.path + "'", &output), 0) << output;
  for (const char* expected :
       {"DATASET \"disparity\"", "DATASET \"setting\"", "H5T_STD_I16LE", "H5T_STD_U8LE",
        "CHUNKED ( 1, 24, 64 )", "SHUFFLE", "DEFLATE", "FILLVALUE", "VALUE  255",
        "H5D_ALLOC_TIME_INCR", "DATASET \"sequence\"", "ATTRIBUTE \"schema_version\"",
        "ATTRIBUTE \"align_corners\""}) {
    EXPECT_NE(output.find(expected), std::string::npos) << "missing " << expected << "\n" << output;
  }
  const std::string level = "LEVEL " + std::to_string(kDefaultDeflateLevel);
  EXPECT_NE(output.find(level), std::string::npos) << "missing " << level << "\n" << output;
}

// /hints/confidence (generate --keep-confidence): written and read back bit for bit, a minimum
// confidence read as no hint, and the dataset's presence enforced on both sides.
TEST(HintStoreTest, ConfidenceRoundTripsAndAMinimumConfidenceRemovesHints) {
  const auto dir = MakeScratchDir("confidence");
  const cv::Size size(24, 10);
  StoreAttributes attributes = TestAttributes(size.width, size.height);
  attributes.confidence_scale = ConfidenceScale(ConfidenceSignal::kCombined);
  std::vector<ImageRecord> records = {TestRecord(0), TestRecord(1)};
  std::mt19937 rng(23);
  std::vector<FusedHint> hints;
  const std::string path = (dir / "hints.h5").string();
  {
    HintStoreWriter writer(path, attributes, records);
    for (size_t row = 0; row < records.size(); ++row) {
      FusedHint hint = RandomHint(rng, size, 0.3);
      hint.confidence = cv::Mat(size, CV_8UC1);
      std::uniform_int_distribution<int> value(1, 255);
      for (int y = 0; y < size.height; ++y) {
        for (int x = 0; x < size.width; ++x) {
          hint.confidence.at<uint8_t>(y, x) =
              hint.disparity.at<int16_t>(y, x) > 0 ? static_cast<uint8_t>(value(rng)) : 0;
        }
      }
      records[row].status = ImageStatus::kDone;
      records[row].coverage = Coverage(hint);
      writer.WriteHint(row, EncodeHint(hint), records[row]);
      hints.push_back(hint);
    }
    FusedHint without = hints[0];
    without.confidence.release();
    const std::string message =
        StoreErrorMessage([&] { writer.WriteHint(0, EncodeHint(without), records[0]); });
    EXPECT_NE(message.find("has no confidence, but the store keeps one"), std::string::npos)
        << message;
    writer.Close();
  }
  const HintStoreReader reader(path);
  ASSERT_TRUE(reader.HasConfidence());
  EXPECT_EQ(reader.confidence_scale(), attributes.confidence_scale);
  for (size_t row = 0; row < hints.size(); ++row) {
    EXPECT_TRUE(SameImage(reader.ReadHint(row).confidence, hints[row].confidence)) << row;
    EXPECT_TRUE(SameImage(reader.ReadConfidence(row), hints[row].confidence)) << row;
  }
  const HintStoreReader confident(path, 128);
  const cv::Mat kept = hints[1].confidence >= 128;
  EXPECT_TRUE(SameImage(confident.ReadValidMask(1), kept));
  const FusedHint hint = confident.ReadHint(1);
  EXPECT_EQ(cv::countNonZero((hint.setting != kHoleSetting) != kept), 0);
  EXPECT_NEAR(hint.coverage, cv::countNonZero(kept) / static_cast<double>(size.area()), 1e-12);

  const TestStore plain = WriteTestStore(MakeScratchDir("confidence-plain"), size, 2, 5);
  EXPECT_FALSE(HintStoreReader(plain.path).HasConfidence());
  const std::string message = StoreErrorMessage([&] { HintStoreReader(plain.path, 10); });
  EXPECT_NE(message.find("needs /hints/confidence"), std::string::npos) << message;
}

}  // namespace
}  // namespace depth_hints::testing
