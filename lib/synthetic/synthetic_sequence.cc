#include "synthetic/synthetic_sequence.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include "synthetic/render.h"
#include "synthetic/scene.h"
#include "util/output_file.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

constexpr double kKittiFocal = 721.5377;  // pixels at kKittiWidth
constexpr double kKittiWidth = 1242.0;

void CheckOptions(const SyntheticSequenceOptions& options) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(fmt::format("synthetic sequence: {}", what));
  };
  require(options.num_frames >= 1, "num_frames must be at least 1");
  require(options.width >= 2 && options.height >= 2, "width and height must be at least 2");
  require(options.supersampling >= 1 && options.supersampling <= 8, "supersampling must be 1 to 8");
  require(std::isfinite(options.metres_per_frame) && options.metres_per_frame >= 0.0,
          "metres_per_frame must be finite and >= 0");
  require(options.drive >= 0 && options.drive <= 9999, "drive must be 0 to 9999");
  require(!options.date.empty(), "date must not be empty");
}

std::string CalibrationText(const SyntheticSequenceOptions& options) {
  const SyntheticCamera c = SyntheticSequenceCamera(options);
  const auto row = [](std::initializer_list<double> values) {
    std::string text;
    for (const double value : values) text += fmt::format(text.empty() ? "{:e}" : " {:e}", value);
    return text;
  };
  const double w = options.width, h = options.height, f = c.focal;
  const std::string identity = row({1, 0, 0, 0, 1, 0, 0, 0, 1});
  // Cameras 00 and 02 are the left camera, 01 and 03 the right one; all are undistorted and
  // rectified already.
  std::string text = "calib_time: 01-Jan-2000 00:00:00\ncorner_dist: 0.000000e+00\n";
  for (int camera = 0; camera < 4; ++camera) {
    const double tx = camera % 2 == 1 ? -c.baseline : 0.0;
    const std::string id = fmt::format("{:02d}", camera);
    text += fmt::format("S_{}: {}\n", id, row({w, h}));
    text += fmt::format("K_{}: {}\n", id, row({f, 0, c.cx, 0, f, c.cy, 0, 0, 1}));
    text += fmt::format("D_{}: {}\n", id, row({0, 0, 0, 0, 0}));
    text += fmt::format("R_{}: {}\n", id, identity);
    text += fmt::format("T_{}: {}\n", id, row({tx, 0, 0}));
    text += fmt::format("S_rect_{}: {}\n", id, row({w, h}));
    text += fmt::format("R_rect_{}: {}\n", id, identity);
    text +=
        fmt::format("P_rect_{}: {}\n", id, row({f, 0, c.cx, f * tx, 0, f, c.cy, 0, 0, 0, 1, 0}));
  }
  return text;
}

// "02" for kLeft, "03" for kRight.
std::string CameraNumber(Side side) { return CameraFolder(side).substr(sizeof("image_") - 1); }

}  // namespace

SyntheticCamera SyntheticSequenceCamera(const SyntheticSequenceOptions& options) {
  SyntheticCamera camera;
  camera.focal = kKittiFocal * options.width / kKittiWidth;
  camera.cx = 0.5 * (options.width - 1);
  camera.cy = 0.5 * (options.height - 1);
  camera.baseline = kSyntheticBaseline;
  return camera;
}

std::string SyntheticSequenceName(const SyntheticSequenceOptions& options) {
  return fmt::format("{0}/{0}_drive_{1:04d}_sync", options.date, options.drive);
}

SyntheticFrame RenderSyntheticFrame(const SyntheticSequenceOptions& options, int frame) {
  CheckOptions(options);
  return synthetic::RenderFrame(synthetic::BuildScene(options), options, frame);
}

std::string GroundTruthDisparityFolder(Side side) { return "disparity_" + CameraNumber(side); }

std::string ThinMaskFolder(Side side) { return "thin_mask_" + CameraNumber(side); }

std::vector<ImageId> WriteSyntheticSequence(const std::string& root,
                                            const SyntheticSequenceOptions& options) {
  CheckOptions(options);
  const std::string sequence = SyntheticSequenceName(options);
  const fs::path sequence_dir = fs::path(root) / sequence;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    fs::create_directories(sequence_dir / CameraFolder(side) / "data");
    fs::create_directories(sequence_dir / GroundTruthDisparityFolder(side));
    fs::create_directories(sequence_dir / ThinMaskFolder(side));
  }
  OutputRule rule;
  rule.job = "sample";
  rule.overwrite = true;
  const fs::path calibration = fs::path(root) / options.date / "calib_cam_to_cam.txt";
  WriteOutputFile(calibration.string(), CalibrationText(options), rule);

  const synthetic::Scene scene = synthetic::BuildScene(options);
  std::vector<ImageId> ids;
  for (int frame = 0; frame < options.num_frames; ++frame) {
    const SyntheticFrame rendered = synthetic::RenderFrame(scene, options, frame);
    const std::string file = FrameFileStem(frame) + ".png";
    std::vector<std::pair<fs::path, cv::Mat>> outputs;
    for (const Side side : {Side::kLeft, Side::kRight}) {
      const SyntheticView& view = rendered.View(side);
      cv::Mat disparity;
      view.disparity.convertTo(disparity, CV_16U, 256.0);
      disparity = cv::max(disparity, 1);  // 0 would mean invalid
      outputs.emplace_back(sequence_dir / CameraFolder(side) / "data" / file, view.image);
      outputs.emplace_back(sequence_dir / GroundTruthDisparityFolder(side) / file, disparity);
      outputs.emplace_back(sequence_dir / ThinMaskFolder(side) / file, view.thin_mask);
      ids.push_back({sequence, frame, side});
    }
    tbb::parallel_for(size_t{0}, outputs.size(), [&](size_t i) {
      std::vector<uchar> png;
      if (!cv::imencode(".png", outputs[i].second, png)) {
        throw std::runtime_error("cannot encode " + outputs[i].first.string());
      }
      WriteOutputFile(outputs[i].first.string(),
                      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
                      rule);
    });
  }
  return ids;
}

}  // namespace depth_hints
