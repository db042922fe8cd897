#include "report/colour_scale.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace depth_hints {
namespace {

struct NamedColourMap {
  const char* name;
  int opencv_map;  // -1: gray
};
const NamedColourMap kColourMaps[] = {{"magma", cv::COLORMAP_MAGMA},
                                      {"viridis", cv::COLORMAP_VIRIDIS},
                                      {"inferno", cv::COLORMAP_INFERNO},
                                      {"plasma", cv::COLORMAP_PLASMA},
                                      {"turbo", cv::COLORMAP_TURBO},
                                      {"jet", cv::COLORMAP_JET},
                                      {"gray", -1}};

int OpenCvColourMap(const std::string& name) {
  for (const NamedColourMap& map : kColourMaps) {
    if (name == map.name) return map.opencv_map;
  }
  throw std::invalid_argument(fmt::format("unknown colour map '{}' (the maps are: {})", name,
                                          fmt::join(ColourMapNames(), ", ")));
}

// The values of `values` that are > 0 and finite, as float.
std::vector<float> PositiveValues(const cv::Mat& values) {
  cv::Mat floats;
  values.convertTo(floats, CV_32F);
  std::vector<float> positive;
  positive.reserve(floats.total());
  for (int y = 0; y < floats.rows; ++y) {
    const float* row = floats.ptr<float>(y);
    for (int x = 0; x < floats.cols; ++x) {
      if (row[x] > 0 && std::isfinite(row[x])) positive.push_back(row[x]);
    }
  }
  return positive;
}

// The value of rank size * percent / 100 in `values` (reordered).
float Percentile(std::vector<float>& values, int percent) {
  const size_t rank = values.size() * percent / 100;
  std::nth_element(values.begin(), values.begin() + rank, values.end());
  return values[rank];
}

}  // namespace

const std::vector<MapUnitsInfo>& MapUnitsList() {
  static const std::vector<MapUnitsInfo> list = {
      {MapUnits::kDisparity, "disparity", "disparity in pixels of the hint"},
      {MapUnits::kDepth, "depth",
       "depth: metres where the image is calibrated, else the store's camera units"},
      {MapUnits::kInverseDepth, "inverse-depth", "1 / depth, in 1/m or 1/camera unit"}};
  return list;
}

std::optional<MapUnits> FindMapUnits(const std::string& name) {
  for (const MapUnitsInfo& info : MapUnitsList()) {
    if (name == info.name) return info.units;
  }
  return std::nullopt;
}

const std::vector<std::string>& ColourMapNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const NamedColourMap& map : kColourMaps) all.push_back(map.name);
    return all;
  }();
  return names;
}

std::optional<NoValueColour> ParseNoValueColour(const std::string& text) {
  if (text == "black") return NoValueColour{text, cv::Scalar::all(0)};
  if (text == "white") return NoValueColour{text, cv::Scalar::all(255)};
  if (text == "gray") return NoValueColour{text, cv::Scalar::all(128)};
  unsigned red = 0, green = 0, blue = 0;
  char rest = 0;
  if (text.size() == 7 &&
      std::sscanf(text.c_str(), "#%2x%2x%2x%c", &red, &green, &blue, &rest) == 3 &&
      text.find_first_not_of("#0123456789abcdefABCDEF") == std::string::npos) {
    return NoValueColour{text, cv::Scalar(blue, green, red)};
  }
  return std::nullopt;
}

cv::Mat ColourScale::Colour(const cv::Mat& values, const NoValueColour& no_value) const {
  if (!(high > low)) {
    throw std::invalid_argument(fmt::format("colour range {}..{} is empty", low, high));
  }
  const int opencv_map = OpenCvColourMap(colour_map);
  cv::Mat floats;
  values.convertTo(floats, CV_32F);
  // Bright is near: large disparity or inverse depth, small depth.
  const bool near_is_low = units == MapUnits::kDepth;
  const float gain = 255.f / (high - low);
  cv::Mat levels(floats.size(), CV_8U), none(floats.size(), CV_8U);
  for (int y = 0; y < floats.rows; ++y) {
    const float* in = floats.ptr<float>(y);
    uint8_t* level = levels.ptr<uint8_t>(y);
    uint8_t* empty = none.ptr<uint8_t>(y);
    for (int x = 0; x < floats.cols; ++x) {
      const float v = in[x];
      empty[x] = v > 0 && std::isfinite(v) ? 0 : 255;
      level[x] = cv::saturate_cast<uint8_t>((near_is_low ? high - v : v - low) * gain);
    }
  }
  cv::Mat coloured;
  if (opencv_map < 0) {
    cv::cvtColor(levels, coloured, cv::COLOR_GRAY2BGR);
  } else {
    cv::applyColorMap(levels, coloured, opencv_map);
  }
  coloured.setTo(no_value.bgr, none);
  return coloured;
}

ColourScale AutomaticScale(const cv::Mat& values, MapUnits units, const std::string& colour_map) {
  std::vector<float> positive = PositiveValues(values);
  ColourScale scale{units, 0.f, 1.f, colour_map};
  if (positive.empty()) return scale;
  scale.high = Percentile(positive, 99);
  if (units == MapUnits::kDepth) scale.low = Percentile(positive, 1);
  scale.high = std::max(scale.high, scale.low + 1e-6f);
  return scale;
}

}  // namespace depth_hints
