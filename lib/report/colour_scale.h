// Colouring a map of values for people: the quantity it shows (disparity, depth, inverse depth),
// the range of values the colours span and the colour map. Near is bright in every quantity; a
// pixel without a value is black unless another colour is chosen.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace depth_hints {

enum class MapUnits { kDisparity, kDepth, kInverseDepth };

struct MapUnitsInfo {
  MapUnits units;
  const char* name;         // as given to --units
  const char* description;  // one line for --help
};
// Every MapUnits once, in the order the help lists them.
const std::vector<MapUnitsInfo>& MapUnitsList();
std::optional<MapUnits> FindMapUnits(const std::string& name);

// The colour maps offered by name: OpenCV's magma (the default), viridis, inferno, plasma, turbo
// and jet, and gray.
const std::vector<std::string>& ColourMapNames();

// The colour of the pixels without a value, as named: "black", "white", "gray" or "#rrggbb".
struct NoValueColour {
  std::string name = "black";
  cv::Scalar bgr = cv::Scalar::all(0);
};
// The colour `text` names (see NoValueColour), or nullopt.
std::optional<NoValueColour> ParseNoValueColour(const std::string& text);

struct ColourScale {
  MapUnits units = MapUnits::kDisparity;
  float low = 0.f, high = 1.f;  // the values at the dark and bright ends (depth: bright and dark)
  std::string colour_map = "magma";

  // `values` (any depth of one channel; <= 0 or not finite = no value) as BGR: values outside
  // [low, high] saturate, no value is `no_value` (the dark end of magma and inferno, far in
  // every quantity, is nearly black). Throws std::invalid_argument for an unknown colour map or
  // high <= low.
  cv::Mat Colour(const cv::Mat& values, const NoValueColour& no_value = {}) const;
};

// The scale of `values` when none is given: disparity and inverse depth from 0 to the 99th
// percentile of the values, depth from their 1st to their 99th percentile (1 when there is
// none; the top at least 1e-6 above the bottom).
ColourScale AutomaticScale(const cv::Mat& values, MapUnits units,
                           const std::string& colour_map = "magma");

}  // namespace depth_hints
