// Pictures of hints for people: the input image above its colour-mapped hint, and the fuller
// sheet of the inspect report that adds the map of the winning sweep setting.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fusion/fusion.h"
#include "report/bar_chart.h"
#include "report/colour_scale.h"

namespace depth_hints {

// The 99th percentile of the positive values of a disparity map (1 when it has none): the top
// of ColourMapDisparity's scale.
float DisparityScaleTop(const cv::Mat& disparity);

// Disparity (any float or int type; <= 0 = no hint) as a BGR image: inverse-depth colours
// (near = bright) scaled from 0 to `top` (values above it saturate), holes black.
cv::Mat ColourMapDisparity(const cv::Mat& disparity, float top);
// The same scaled to the map's own DisparityScaleTop.
cv::Mat ColourMapDisparity(const cv::Mat& disparity);

// One map of a picture: what it is (a caption; its coverage is added) and its values in the
// picture's units, <= 0 where there is none.
struct PicturePanel {
  std::string caption;
  cv::Mat values;
};

// A hint's error at the points of a ground truth, drawn over the input image.
struct TruthOverlay {
  std::string caption;  // what the truth and the error are
  cv::Mat error;        // CV_32FC1 at the panels' size: NaN without truth, < 0 truth without hint
  float top = 1.f;      // the error at the top of its colour bar
  std::string units;    // of the error
};

struct HintPictureStyle {
  ColourScale scale;        // for every panel, so that they compare
  std::string unit_label;   // written at the end of the colour bar, e.g. "px at 1024x320", "m"
  bool title = true;        // false: no title line (a figure whose caption says it)
  NoValueColour no_hint{};  // of the panels' pixels without a value
};

// A picture for people, BGR, at least 768 px wide, ready for cv::imwrite: the title (unless
// style.title is false), the RGB input image, each panel with its caption and coverage, one
// colour bar for all panels, and the overlay with its own colour bar when there is one. Throws
// std::invalid_argument when there is no panel or the panels or the overlay differ in size.
cv::Mat HintPicture(const std::string& title, const cv::Mat& input_rgb,
                    const std::vector<PicturePanel>& panels, const HintPictureStyle& style,
                    const TruthOverlay* overlay = nullptr);

// The BGR colour that shows sweep setting `setting` of `settings` in setting maps and charts;
// distinct colours for up to 19 settings, samples of a continuous map beyond.
cv::Scalar SettingColour(size_t setting, size_t settings);
// CV_8UC1 setting indices as a BGR image in SettingColour, holes (kHoleSetting) black.
cv::Mat ColourMapSettings(const cv::Mat& setting, size_t settings);

// A confidence map (CV_8UC1, 0 = no hint, 1..255 higher = more likely right) as a BGR image:
// viridis from 1 (dark) to 255 (bright), holes black.
cv::Mat ColourMapConfidence(const cv::Mat& confidence);

// What a sheet shows below the setting map, besides the hint's confidence.
struct SheetExtras {
  std::string confidence_scale;   // what a confidence value means, written under the map's scale
  std::string charts_note;        // a line above the charts: what they are, or why there are none
  std::vector<LineChart> charts;  // drawn one below the other at the sheet's width
};

// One stored hint for the inspect report, as a BGR picture at least 768 px wide: `title` and
// `subtitle` lines, then the input image (`input_rgb`; when empty, `missing_input` is written in
// its place), the colour-mapped disparity with its scale in px, the winning setting map with
// a legend of `setting_names`, when the hint has a confidence its map with a scale and
// `extras.confidence_scale`, then `extras.charts_note` and `extras.charts`. Throws
// std::invalid_argument on a hint of the wrong types.
cv::Mat HintSheet(const std::string& title, const std::string& subtitle, const cv::Mat& input_rgb,
                  const std::string& missing_input, const FusedHint& hint,
                  const std::vector<std::string>& setting_names, const SheetExtras& extras = {});

}  // namespace depth_hints
