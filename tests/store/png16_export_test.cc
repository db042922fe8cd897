#include "store/png16_export.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "store/hint_export.h"
#include "store/hint_store_reader.h"
#include "store_test_data.h"

namespace depth_hints::testing {
namespace {

// Rows 0, 1 and 3 done with KITTI-like hints (row 0 also with pixels whose winning setting found
// disparity 0), row 2 failed.
std::string WriteKittiLikeStore(const std::filesystem::path& dir, cv::Size size) {
  const std::string path = (dir / "hints.h5").string();
  std::vector<ImageRecord> records = {TestRecord(0), TestRecord(1), TestRecord(2), TestRecord(3)};
  HintStoreWriter writer(path, TestAttributes(size.width, size.height), records);
  std::mt19937 rng(7);
  for (size_t row = 0; row < records.size(); ++row) {
    if (row == 2) {
      records[row].status = ImageStatus::kFailed;
      records[row].error = "cannot read it";
      writer.WriteFailure(row, records[row]);
      continue;
    }
    FusedHint hint = RealisticHint(rng, size);
    if (row == 0) hint.disparity(cv::Rect(0, size.height - 2, 5, 2)).setTo(kZeroDisparityHole);
    records[row].status = ImageStatus::kDone;
    records[row].coverage = Coverage(hint);
    writer.WriteHint(row, EncodeHint(hint), records[row]);
  }
  writer.Close();
  return path;
}

// export --format png16: every done row's PNG read back is its disparity within 1/256 px, 0
// exactly where it has no hint; the file is what cv::imwrite writes; the JSON beside it turns it
// into the store's depth (and, calibrated, metric depth).
TEST(Png16ExportTest, RoundTripsTheStoresDisparityAndDepth) {
  const auto dir = MakeScratchDir("png16_export");
  const cv::Size size(96, 32);
  const HintStoreReader reader(WriteKittiLikeStore(dir, size));
  const std::filesystem::path out = dir / "png16";
  const HintExport exported = ExportHints(reader, out.string(), ExportFormat::kPng16);
  EXPECT_EQ(exported.written, 3u);
  EXPECT_EQ(exported.without_hint, std::vector<size_t>{2});
  for (size_t row = 0; row < reader.size(); ++row) {
    const ImageRecord& record = reader.record(row);
    const std::filesystem::path stem =
        out / record.id.sequence / CameraFolder(record.id.side) / FrameFileStem(record.id.frame);
    if (record.status != ImageStatus::kDone) {
      EXPECT_FALSE(std::filesystem::exists(stem.string() + ".png"));
      EXPECT_FALSE(std::filesystem::exists(stem.string() + ".json"));
      continue;
    }
    const std::string png_bytes = ReadBytes(stem.string() + ".png");
    const cv::Mat png =
        cv::imdecode(std::vector<uchar>(png_bytes.begin(), png_bytes.end()), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(png.type(), CV_16UC1) << stem;
    ASSERT_EQ(png.size(), size) << stem;
    std::vector<uchar> opencv_bytes;
    cv::imencode(".png", png, opencv_bytes);
    EXPECT_TRUE(png_bytes == std::string(opencv_bytes.begin(), opencv_bytes.end())) << stem;

    const cv::Mat disparity = reader.ReadDisparity(row);
    const cv::Mat depth = reader.ReadDepth(row);
    const nlohmann::json json = nlohmann::json::parse(ReadBytes(stem.string() + ".json"));
    EXPECT_EQ(json["width"], size.width);
    EXPECT_EQ(json["height"], size.height);
    EXPECT_EQ(json["disparity_scale"], 256);
    const float fx = json["fx"], baseline = json["baseline"];
    EXPECT_EQ(fx, reader.camera().fx);
    EXPECT_EQ(baseline, reader.camera().baseline);
    EXPECT_EQ(json["calibration"].is_null(), !record.calibration.has_value());
    const cv::Mat metric = record.calibration ? reader.ReadMetricDepth(row) : cv::Mat();
    int holes = 0;
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const float stored = disparity.at<float>(y, x);
        const int value = png.at<uint16_t>(y, x);
        if (stored <= 0.f) {
          ++holes;
          ASSERT_EQ(value, 0) << stem << " at " << x << "," << y;
          continue;
        }
        ASSERT_GT(value, 0) << stem << " at " << x << "," << y;
        ASSERT_LE(std::abs(value / 256.f - stored), 1.f / 256) << stem << " at " << x << "," << y;
        const float png_depth = fx * baseline / (static_cast<float>(value) / 256.f);
        ASSERT_NEAR(png_depth, depth.at<float>(y, x), 1e-5f * depth.at<float>(y, x));
        if (record.calibration) {
          const nlohmann::json& calibration = json["calibration"];
          const double source_disparity =
              value / 256.0 * calibration["source_width"].get<double>() / size.width +
              calibration["doffs"].get<double>();
          const double metres = calibration["fx"].get<double>() *
                                calibration["baseline"].get<double>() / source_disparity;
          ASSERT_NEAR(metres, metric.at<float>(y, x), 1e-4 * metres);
        }
      }
    }
    EXPECT_GT(holes, 0) << stem;
  }
}

// A disparity of 256 px or more has no KITTI PNG value: the file is named and nothing is written.
TEST(Png16ExportTest, RefusesDisparitiesAKittiPngCannotHold) {
  const auto dir = MakeScratchDir("png16_too_large");
  const std::string path = (dir / "d.png").string();
  cv::Mat disparity(2, 3, CV_32FC1, cv::Scalar(12.5f));
  EXPECT_EQ(KittiDisparityImage(path, disparity).at<uint16_t>(1, 2), 12.5 * 256);
  disparity.at<float>(1, 2) = 256.f;
  const std::string message = StoreErrorMessage([&] { KittiDisparityImage(path, disparity); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("does not fit in a KITTI 16-bit PNG"), std::string::npos) << message;
  EXPECT_THROW(WriteKittiDisparityPng(path, disparity, {}), StoreError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace depth_hints::testing
