#include "report/hint_picture.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "dataset/hint_camera.h"
#include "report/drawing.h"

namespace depth_hints {
namespace {

// Kelly's colours of maximum contrast (BGR), without white, black and the darkest olive, so that
// none is mistaken for a hole.
const cv::Scalar kDistinctColours[] = {
    {0, 195, 243},   {151, 86, 135},  {0, 132, 243}, {241, 202, 161}, {50, 0, 190},
    {128, 178, 194}, {130, 132, 132}, {86, 136, 0},  {172, 143, 230}, {165, 103, 0},
    {121, 147, 249}, {151, 78, 96},   {0, 166, 246}, {108, 68, 179},  {0, 211, 220},
    {23, 45, 136},   {0, 182, 141},   {34, 69, 101}, {34, 88, 226}};
constexpr size_t kDistinctCount = sizeof(kDistinctColours) / sizeof(kDistinctColours[0]);

constexpr int kMinSheetWidth = 768;
constexpr double kTextScale = 0.55;
constexpr int kCaptionHeight = 26;
const cv::Scalar kSheetBackground(245, 245, 245);

// A strip of `width` with `text` on it, as a caption above a panel.
cv::Mat Caption(int width, const std::string& text, int height = kCaptionHeight,
                double scale = kTextScale, int thickness = 1) {
  cv::Mat strip(height, width, CV_8UC3, kSheetBackground);
  drawing::DrawText(strip, text, 8, height - 8, scale, drawing::kInk, thickness);
  return strip;
}

// A colour bar from `low` to `high` `units`, with ticks (rounded to whole numbers when `whole`),
// as a strip of `width`: `colour` turns a CV_32F ramp of values into BGR.
template <typename ColourMap>
cv::Mat ScaleStrip(int width, float low, float high, const std::string& units,
                   const ColourMap& colour, bool whole = false) {
  constexpr int kHeight = 44, kBar = 14, kMargin = 8;
  cv::Mat strip(kHeight, width, CV_8UC3, kSheetBackground);
  const int bar_width = width - 2 * kMargin;
  cv::Mat ramp(1, bar_width, CV_32F);
  for (int x = 0; x < bar_width; ++x) {
    ramp.at<float>(0, x) = low + (high - low) * (x + 0.5f) / bar_width;
  }
  cv::Mat coloured = colour(ramp);
  cv::resize(coloured, coloured, {bar_width, kBar}, 0, 0, cv::INTER_NEAREST);
  coloured.copyTo(strip(cv::Rect(kMargin, 4, bar_width, kBar)));
  constexpr int kTicks = 4;
  for (int i = 0; i <= kTicks; ++i) {
    const int x = kMargin + (bar_width - 1) * i / kTicks;
    cv::line(strip, {x, 4 + kBar}, {x, 4 + kBar + 4}, drawing::kInk, 1);
    const float exact = low + (high - low) * i / kTicks;
    const float value = whole ? std::round(exact) : exact;
    const std::string label = fmt::format("{:.3g}{}", value, i == kTicks ? " " + units : "");
    const int label_width = drawing::TextSize(label, 0.45).width;
    const int left = std::clamp(x - label_width / 2, 0, width - label_width);
    drawing::DrawText(strip, label, left, kHeight - 6, 0.45);
  }
  return strip;
}

// The colour bar of `scale`, in `units`.
cv::Mat ScaleStrip(int width, const ColourScale& scale, const std::string& units) {
  return ScaleStrip(width, scale.low, scale.high, units,
                    [&scale](const cv::Mat& ramp) { return scale.Colour(ramp); });
}

// The confidence colour scale, 1..255.
cv::Mat ConfidenceScaleStrip(int width) {
  return ScaleStrip(
      width, 0.f, 255.f, "",
      [](const cv::Mat& ramp) {
        cv::Mat levels;
        cv::max(ramp, 1.f, levels);
        levels.convertTo(levels, CV_8U);
        return ColourMapConfidence(levels);
      },
      true);
}

// `text` wrapped into a strip of `width`, as tall as its lines need.
cv::Mat TextStrip(int width, const std::string& text) {
  const int line_height = drawing::TextSize("Ay", kTextScale).height * 2;
  cv::Mat canvas(20 + line_height * static_cast<int>(text.size() + 1), width, CV_8UC3,
                 kSheetBackground);
  const int next = drawing::DrawWrappedText(canvas, text, 8, 18, width - 16, kTextScale);
  return canvas.rowRange(0, std::min(canvas.rows, next - line_height + 10)).clone();
}

// Swatches with the setting names, wrapped into as many rows of `width` as needed.
cv::Mat SettingLegend(int width, const std::vector<std::string>& names) {
  constexpr int kRow = 24, kSwatch = 14, kGap = 18;
  std::vector<cv::Point> origins;
  int x = 8, y = 0;
  for (const std::string& name : names) {
    const int item = kSwatch + 6 + drawing::TextSize(name, kTextScale).width;
    if (x + item > width - 8 && x > 8) {
      x = 8;
      y += kRow;
    }
    origins.push_back({x, y});
    x += item + kGap;
  }
  const int hole_item = kSwatch + 6 + drawing::TextSize("no hint", kTextScale).width;
  if (x + hole_item > width - 8 && x > 8) {
    x = 8;
    y += kRow;
  }
  origins.push_back({x, y});
  cv::Mat legend(y + kRow + 6, width, CV_8UC3, kSheetBackground);
  for (size_t k = 0; k <= names.size(); ++k) {
    const cv::Point origin = origins[k] + cv::Point(0, 5);
    const bool hole = k == names.size();
    const cv::Rect swatch(origin.x, origin.y, kSwatch, kSwatch);
    cv::rectangle(legend, swatch, hole ? cv::Scalar(0, 0, 0) : SettingColour(k, names.size()),
                  cv::FILLED);
    cv::rectangle(legend, swatch, drawing::kInk, 1);
    drawing::DrawText(legend, hole ? "no hint" : names[k], origin.x + kSwatch + 6,
                      origin.y + kSwatch - 1, kTextScale);
  }
  return legend;
}

// `image` scaled by an integer factor (nearest neighbour, so hint pixels stay sharp).
cv::Mat Enlarged(const cv::Mat& image, int factor) {
  if (factor == 1) return image;
  cv::Mat enlarged;
  cv::resize(image, enlarged, {}, factor, factor, cv::INTER_NEAREST);
  return enlarged;
}

// The truth's points over a darkened grey copy of `input` (already enlarged by `factor`): each
// point coloured by its error on `scale` (an error of exactly 0 as the scale's bottom), white
// where the truth has no hint.
cv::Mat DrawTruthOverlay(const cv::Mat& input, const cv::Mat& error, const ColourScale& scale,
                         int factor) {
  cv::Mat grey, canvas;
  cv::cvtColor(input, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey, CV_8U, 0.45);
  cv::cvtColor(grey, canvas, cv::COLOR_GRAY2BGR);
  cv::Mat shown = error.clone();  // an error of 0 is a value, not "none"
  shown.forEach<float>([](float& value, const int*) {
    if (!std::isnan(value)) value = std::max(value, std::numeric_limits<float>::min());
  });
  const cv::Mat colours = scale.Colour(shown);
  const int radius = std::max(1, factor / 2);
  for (int y = 0; y < error.rows; ++y) {
    const float* row = error.ptr<float>(y);
    for (int x = 0; x < error.cols; ++x) {
      if (std::isnan(row[x])) continue;
      const cv::Vec3b c = colours.at<cv::Vec3b>(y, x);
      const cv::Scalar colour =
          row[x] < 0 ? cv::Scalar(255, 255, 255) : cv::Scalar(c[0], c[1], c[2]);
      cv::circle(canvas, {x * factor + factor / 2, y * factor + factor / 2}, radius, colour,
                 cv::FILLED);
    }
  }
  return canvas;
}

}  // namespace

float DisparityScaleTop(const cv::Mat& disparity) {
  return AutomaticScale(disparity, MapUnits::kDisparity).high;
}

cv::Mat ColourMapDisparity(const cv::Mat& disparity, float top) {
  return ColourScale{MapUnits::kDisparity, 0.f, top}.Colour(disparity);
}

cv::Mat ColourMapDisparity(const cv::Mat& disparity) {
  return ColourMapDisparity(disparity, DisparityScaleTop(disparity));
}

cv::Mat HintPicture(const std::string& title, const cv::Mat& input_rgb,
                    const std::vector<PicturePanel>& panels, const HintPictureStyle& style,
                    const TruthOverlay* overlay) {
  if (panels.empty()) throw std::invalid_argument("HintPicture needs a panel");
  const cv::Size size = panels.front().values.size();
  for (const PicturePanel& panel : panels) {
    if (panel.values.size() != size) {
      throw std::invalid_argument("HintPicture's panels differ in size");
    }
  }
  if (overlay != nullptr && (overlay->error.size() != size || overlay->error.type() != CV_32FC1)) {
    throw std::invalid_argument("HintPicture's overlay must be CV_32FC1 of the panels' size");
  }
  const int factor = std::max(1, (kMinSheetWidth + size.width - 1) / size.width);
  const int width = size.width * factor;
  cv::Mat input_panel;
  cv::cvtColor(input_rgb, input_panel, cv::COLOR_RGB2BGR);
  cv::resize(input_panel, input_panel, {width, size.height * factor}, 0, 0, cv::INTER_AREA);
  std::vector<cv::Mat> parts;
  if (style.title) parts.push_back(Caption(width, title, 34, 0.7, 2));
  parts.push_back(input_panel);
  for (const PicturePanel& panel : panels) {
    cv::Mat values;
    panel.values.convertTo(values, CV_32F);
    const double coverage = static_cast<double>(cv::countNonZero(values > 0)) / size.area();
    parts.push_back(Caption(width, fmt::format("{} (near is bright, {}: none), coverage {:.1f} %",
                                               panel.caption, style.no_hint.name, 100 * coverage)));
    parts.push_back(Enlarged(style.scale.Colour(values, style.no_hint), factor));
  }
  parts.push_back(ScaleStrip(width, style.scale, style.unit_label));
  if (overlay != nullptr) {
    const ColourScale error_scale{MapUnits::kDisparity, 0.f, overlay->top, "turbo"};
    parts.push_back(Caption(width, overlay->caption + " (white: truth without a hint)"));
    parts.push_back(DrawTruthOverlay(input_panel, overlay->error, error_scale, factor));
    parts.push_back(ScaleStrip(width, error_scale, overlay->units));
  }
  cv::Mat picture;
  cv::vconcat(parts, picture);
  return picture;
}

cv::Scalar SettingColour(size_t setting, size_t settings) {
  if (settings <= kDistinctCount) return kDistinctColours[setting % kDistinctCount];
  cv::Mat level(1, 1, CV_8U, cv::Scalar(static_cast<double>(setting * 255 / (settings - 1))));
  cv::Mat colour;
  cv::applyColorMap(level, colour, cv::COLORMAP_TURBO);
  const cv::Vec3b bgr = colour.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(bgr[0]), static_cast<double>(bgr[1]), static_cast<double>(bgr[2])};
}

cv::Mat ColourMapSettings(const cv::Mat& setting, size_t settings) {
  std::vector<cv::Vec3b> lookup(256, cv::Vec3b(0, 0, 0));
  for (size_t k = 0; k < settings && k < kHoleSetting; ++k) {
    const cv::Scalar colour = SettingColour(k, settings);
    lookup[k] = cv::Vec3b(static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]),
                          static_cast<uchar>(colour[2]));
  }
  cv::Mat coloured(setting.size(), CV_8UC3);
  for (int y = 0; y < setting.rows; ++y) {
    const uint8_t* in = setting.ptr<uint8_t>(y);
    cv::Vec3b* out = coloured.ptr<cv::Vec3b>(y);
    for (int x = 0; x < setting.cols; ++x) out[x] = lookup[in[x]];
  }
  return coloured;
}

cv::Mat ColourMapConfidence(const cv::Mat& confidence) {
  cv::Mat coloured;
  cv::applyColorMap(confidence, coloured, cv::COLORMAP_VIRIDIS);
  coloured.setTo(cv::Scalar::all(0), confidence == 0);
  return coloured;
}

cv::Mat HintSheet(const std::string& title, const std::string& subtitle, const cv::Mat& input_rgb,
                  const std::string& missing_input, const FusedHint& hint,
                  const std::vector<std::string>& setting_names, const SheetExtras& extras) {
  if (hint.disparity.type() != CV_16SC1 || hint.setting.type() != CV_8UC1 ||
      hint.disparity.size() != hint.setting.size() ||
      (!hint.confidence.empty() &&
       (hint.confidence.type() != CV_8UC1 || hint.confidence.size() != hint.disparity.size()))) {
    throw std::invalid_argument(
        "HintSheet needs a CV_16SC1 disparity, a CV_8UC1 setting map and no or a CV_8UC1 "
        "confidence, of one size");
  }
  const cv::Size size = hint.disparity.size();
  const int factor = std::max(1, (kMinSheetWidth + size.width - 1) / size.width);
  const int width = size.width * factor;

  cv::Mat input_panel;
  if (input_rgb.empty()) {
    input_panel = cv::Mat(size.height * factor, width, CV_8UC3, cv::Scalar(90, 90, 90));
    drawing::DrawWrappedText(input_panel, missing_input, 12, 28, width - 24, kTextScale,
                             drawing::kPaper);
  } else {
    cv::cvtColor(input_rgb, input_panel, cv::COLOR_RGB2BGR);
    cv::resize(input_panel, input_panel, {width, size.height * factor}, 0, 0, cv::INTER_AREA);
  }
  cv::Mat disparity_px;
  hint.disparity.convertTo(disparity_px, CV_32F, 1.0 / kDisparityScale);
  const float top = DisparityScaleTop(disparity_px);

  std::vector<cv::Mat> parts = {
      Caption(width, title, 34, 0.7, 2),
      Caption(width, subtitle),
      Caption(width, "input image"),
      input_panel,
      Caption(width, "hint: disparity in px (near is bright), black where there is no hint"),
      Enlarged(ColourMapDisparity(disparity_px, top), factor),
      ScaleStrip(width, ColourScale{MapUnits::kDisparity, 0.f, top}, "px"),
      Caption(width, "winning sweep setting (block size x disparities), black where no hint"),
      Enlarged(ColourMapSettings(hint.setting, setting_names.size()), factor),
      SettingLegend(width, setting_names)};
  if (!hint.confidence.empty()) {
    parts.push_back(Caption(
        width, "confidence: higher is brighter (more likely right), black where there is no hint"));
    parts.push_back(Enlarged(ColourMapConfidence(hint.confidence), factor));
    parts.push_back(ConfidenceScaleStrip(width));
    if (!extras.confidence_scale.empty()) {
      parts.push_back(TextStrip(width, "confidence scale: " + extras.confidence_scale));
    }
  }
  if (!extras.charts_note.empty()) parts.push_back(TextStrip(width, extras.charts_note));
  for (const LineChart& chart : extras.charts) {
    parts.push_back(DrawLineChart(chart, {width, std::max(360, width * 7 / 16)}));
  }
  cv::Mat sheet;
  cv::vconcat(parts, sheet);
  return sheet;
}

}  // namespace depth_hints
