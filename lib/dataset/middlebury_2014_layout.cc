#include "dataset/middlebury_2014_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "dataset/manifest_lines.h"
#include "dataset/stereo_calibration.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// Middlebury calib.txt: "key=value" lines; cam0 is "[f 0 cx; 0 f cy; 0 0 1]", baseline in mm.
StereoCalibration ReadMiddleburyCalibration(const std::string& path) {
  std::map<std::string, std::string> values;
  std::istringstream lines(ReadWholeFile(path, "Middlebury calibration"));
  std::string text;
  while (std::getline(lines, text)) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const size_t equals = text.find('=');
    if (equals == std::string::npos) continue;
    values[std::string(TrimBlanks(std::string_view(text).substr(0, equals)))] =
        std::string(TrimBlanks(std::string_view(text).substr(equals + 1)));
  }
  const auto value = [&](const char* key) -> std::string_view {
    const auto found = values.find(key);
    if (found == values.end()) throw std::runtime_error(fmt::format("{}: no '{}='", path, key));
    return std::string_view(found->second);
  };
  const auto number = [&](const char* key, std::string_view text) {
    const std::optional<double> parsed = ParseNumber(TrimBlanks(text));
    if (!parsed) {
      throw std::runtime_error(fmt::format("{}: {} '{}' is not a number", path, key, text));
    }
    return *parsed;
  };
  // The focal length is the first entry of the cam0 matrix.
  std::string_view camera = value("cam0");
  if (camera.empty() || camera.front() != '[') {
    throw std::runtime_error(
        fmt::format("{}: cam0 '{}' is not a [f 0 cx; ...] matrix", path, camera));
  }
  camera = TrimBlanks(camera.substr(1));
  StereoCalibration calibration;
  calibration.fx = number("cam0 focal length", camera.substr(0, camera.find_first_of(" \t;]")));
  calibration.baseline = number("baseline", value("baseline")) / 1000.0;
  calibration.doffs = number("doffs", value("doffs"));
  if (!CalibrationProblem(calibration).empty()) {
    throw std::runtime_error(fmt::format("{}: focal length {}, baseline {} mm, doffs {}: {}", path,
                                         calibration.fx, calibration.baseline * 1000.0,
                                         calibration.doffs, CalibrationProblem(calibration)));
  }
  return calibration;
}

}  // namespace

StereoManifest Middlebury2014Manifest(const std::string& root) {
  std::error_code error;
  if (!fs::is_directory(root, error)) {
    throw std::runtime_error(fmt::format("Middlebury root {} is not a readable folder", root));
  }
  std::vector<fs::path> scenes;
  if (fs::exists(fs::path(root) / "im0.png", error)) scenes.push_back(fs::path(root) / "");
  for (auto it = fs::recursive_directory_iterator(root, error);
       it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (it->is_directory(error) && fs::exists(it->path() / "im0.png", error)) {
      scenes.push_back(it->path());
    }
  }
  std::sort(scenes.begin(), scenes.end());
  StereoManifest manifest;
  manifest.source = root;
  for (const fs::path& scene : scenes) {
    ManifestPair pair;
    const std::string relative = scene.lexically_relative(root).generic_string();
    pair.sequence = relative == "."
                        ? fs::path(AbsoluteNormal(scene)).parent_path().filename().string()
                        : relative;
    pair.left_path = AbsoluteNormal(scene / "im0.png");
    pair.right_path = AbsoluteNormal(scene / "im1.png");
    const fs::path calibration = scene / "calib.txt";
    if (fs::exists(calibration, error)) {
      try {
        pair.calibration = ReadMiddleburyCalibration(calibration.string());
      } catch (const std::runtime_error& bad_calibration) {
        manifest.lines.push_back(BadScannedLine(std::move(pair), bad_calibration.what()));
        continue;
      }
    }
    manifest.lines.push_back(ScannedLine(std::move(pair)));
  }
  if (manifest.lines.empty()) {
    throw std::runtime_error(
        fmt::format("{} holds no Middlebury 2014 scene (a folder with im0.png and im1.png)", root));
  }
  manifest.sha256 = ListingSha256(manifest.lines);
  return manifest;
}

std::optional<std::string> Middlebury2014DisparityTruthPath(const std::string& root,
                                                            const ImageId& id) {
  if (id.side != Side::kLeft) return std::nullopt;
  // "2014-MiddEval3-trainingQ/Motorcycle"
  return (fs::path(root) / id.sequence / "disp0GT.pfm").string();
}

}  // namespace depth_hints
