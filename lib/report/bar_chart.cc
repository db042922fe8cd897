#include "report/bar_chart.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "report/drawing.h"

namespace depth_hints {
namespace {

constexpr double kTitleScale = 0.8, kLabelScale = 0.6, kTickScale = 0.5;
const cv::Scalar kBarColour(180, 119, 31);

// A tick step of 1, 2, 2.5 or 5 times a power of ten giving about `ticks` intervals up to `top`.
double NiceStep(double top, int ticks) {
  const double rough = top / ticks;
  const double magnitude = std::pow(10.0, std::floor(std::log10(rough)));
  for (const double factor : {1.0, 2.0, 2.5, 5.0}) {
    if (factor * magnitude >= rough) return factor * magnitude;
  }
  return 10.0 * magnitude;
}

std::string TickLabel(double value, const std::string& unit) {
  return fmt::format("{:g}{}", std::round(value * 1e6) / 1e6 + 0.0, unit);  // + 0.0: no "-0"
}

// The plot area of a chart whose y axis runs from 0 to a round value at or above `highest`,
// with the title, the y ticks, grid lines and both axis labels drawn.
struct ValueAxes {
  cv::Rect plot;
  double top = 1.0;
  int bottom() const { return plot.y + plot.height; }
  int YOf(double value) const {
    return bottom() - static_cast<int>(std::lround(value / top * plot.height));
  }
};

ValueAxes DrawValueAxes(cv::Mat& image, const std::string& title, const std::string& x_label,
                        const std::string& y_label, const std::string& y_unit, double highest) {
  const cv::Size size = image.size();
  const double step = NiceStep(highest > 0 ? highest : 1.0, 5);
  ValueAxes axes;
  axes.top = std::max(1.0, std::ceil(highest / step)) * step;
  // Plot area: room for the title above, the y ticks and label left, the x ticks and label below.
  std::string widest_tick;
  for (double value = 0; value <= axes.top + step / 2; value += step) {
    const std::string label = TickLabel(value, y_unit);
    if (label.size() > widest_tick.size()) widest_tick = label;
  }
  const int left = 48 + drawing::TextSize(widest_tick, kTickScale).width;
  const int right = size.width - 24, plot_top = 62, bottom = size.height - 64;
  axes.plot = cv::Rect(left, plot_top, right - left, bottom - plot_top);

  drawing::DrawCentredText(image, title, size.width / 2, 36, kTitleScale, drawing::kInk, 2);
  for (double value = 0; value <= axes.top + step / 2; value += step) {
    const int y = axes.YOf(value);
    cv::line(image, {left, y}, {right, y}, drawing::kFaint, 1);
    cv::line(image, {left - 5, y}, {left, y}, drawing::kInk, 1);
    const std::string label = TickLabel(value, y_unit);
    drawing::DrawText(image, label, left - 9 - drawing::TextSize(label, kTickScale).width, y + 6,
                      kTickScale);
  }
  drawing::DrawVerticalText(image, y_label, 18, plot_top + axes.plot.height / 2, kLabelScale);
  drawing::DrawCentredText(image, x_label, left + axes.plot.width / 2, size.height - 12,
                           kLabelScale);
  return axes;
}

// The two axis lines, drawn over what the plot holds.
void DrawAxisLines(cv::Mat& image, const ValueAxes& axes) {
  const cv::Rect& plot = axes.plot;
  cv::line(image, {plot.x, plot.y}, {plot.x, axes.bottom()}, drawing::kInk, 1);
  cv::line(image, {plot.x, axes.bottom()}, {plot.x + plot.width, axes.bottom()}, drawing::kInk, 1);
}

}  // namespace

cv::Mat DrawBarChart(const BarChart& chart, cv::Size size) {
  const size_t bars = chart.values.size();
  if (bars == 0 || (!chart.bar_labels.empty() && chart.bar_labels.size() != bars) ||
      (!chart.edge_labels.empty() && chart.edge_labels.size() != bars + 1) ||
      (!chart.colours.empty() && chart.colours.size() != bars)) {
    throw std::invalid_argument(fmt::format(
        "bar chart '{}': {} values need as many bar labels and colours and one more edge label",
        chart.title, bars));
  }
  cv::Mat image(size, CV_8UC3, drawing::kPaper);
  const double highest = *std::max_element(chart.values.begin(), chart.values.end());
  const ValueAxes axes =
      DrawValueAxes(image, chart.title, chart.x_label, chart.y_label, chart.y_unit, highest);
  const cv::Rect& plot = axes.plot;
  const int left = plot.x, bottom = axes.bottom();

  const double slot = static_cast<double>(plot.width) / bars;
  const int gap = slot >= 12 ? std::max(1, static_cast<int>(slot * 0.15)) : 0;
  for (size_t i = 0; i < bars; ++i) {
    const int x0 = left + static_cast<int>(std::lround(i * slot)) + gap / 2;
    const int x1 = left + static_cast<int>(std::lround((i + 1) * slot)) - (gap + 1) / 2;
    const int y = axes.YOf(chart.values[i]);
    const cv::Scalar colour = chart.colours.empty() ? kBarColour : chart.colours[i];
    if (y < bottom) cv::rectangle(image, {x0, y}, {x1 - 1, bottom - 1}, colour, cv::FILLED);
    const int centre = (x0 + x1) / 2;
    if (chart.value_labels) {
      drawing::DrawCentredText(image, fmt::format("{:.1f}{}", chart.values[i], chart.y_unit),
                               centre, y - 6, kTickScale);
    }
    if (!chart.bar_labels.empty()) {
      drawing::DrawCentredText(image, chart.bar_labels[i], centre, bottom + 22, kTickScale);
    }
  }
  if (!chart.edge_labels.empty()) {
    int widest = 0;
    for (const std::string& label : chart.edge_labels) {
      widest = std::max(widest, drawing::TextSize(label, kTickScale).width);
    }
    const size_t every = static_cast<size_t>(std::ceil((widest + 12) / slot));
    for (size_t i = 0; i <= bars; i += std::max<size_t>(every, 1)) {
      const int x = left + static_cast<int>(std::lround(i * slot));
      cv::line(image, {x, bottom}, {x, bottom + 5}, drawing::kInk, 1);
      drawing::DrawCentredText(image, chart.edge_labels[i], x, bottom + 22, kTickScale);
    }
  }
  DrawAxisLines(image, axes);
  return image;
}

cv::Mat DrawLineChart(const LineChart& chart, cv::Size size) {
  double x_low = INFINITY, x_high = -INFINITY, highest = 0;
  for (const LineSeries& series : chart.series) {
    if (series.x.size() != series.y.size()) {
      throw std::invalid_argument(
          fmt::format("line chart '{}': series '{}' has {} x and {} y values", chart.title,
                      series.name, series.x.size(), series.y.size()));
    }
    for (size_t i = 0; i < series.x.size(); ++i) {
      if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) continue;
      x_low = std::min(x_low, series.x[i]);
      x_high = std::max(x_high, series.x[i]);
      highest = std::max(highest, series.y[i]);
    }
  }
  if (!(x_low <= x_high)) {
    throw std::invalid_argument(fmt::format("line chart '{}': no finite point", chart.title));
  }
  if (x_high == x_low) x_high = x_low + 1;
  cv::Mat image(size, CV_8UC3, drawing::kPaper);
  const ValueAxes axes =
      DrawValueAxes(image, chart.title, chart.x_label, chart.y_label, chart.y_unit, highest);
  const cv::Rect& plot = axes.plot;
  const auto x_of = [&](double x) {
    return plot.x + static_cast<int>(std::lround((x - x_low) / (x_high - x_low) * plot.width));
  };
  const double step = NiceStep((x_high - x_low) * chart.x_scale, 5) / chart.x_scale;
  for (double x = std::ceil(x_low / step - 1e-9) * step; x <= x_high + step * 1e-6; x += step) {
    const int at = x_of(x);
    cv::line(image, {at, axes.bottom()}, {at, axes.bottom() + 5}, drawing::kInk, 1);
    drawing::DrawCentredText(image, TickLabel(x * chart.x_scale, chart.x_unit), at,
                             axes.bottom() + 22, kTickScale);
  }
  for (const LineSeries& series : chart.series) {
    for (size_t i = 1; i < series.x.size(); ++i) {
      if (!std::isfinite(series.y[i - 1]) || !std::isfinite(series.y[i]) ||
          !std::isfinite(series.x[i - 1]) || !std::isfinite(series.x[i])) {
        continue;
      }
      cv::line(image, {x_of(series.x[i - 1]), axes.YOf(series.y[i - 1])},
               {x_of(series.x[i]), axes.YOf(series.y[i])}, series.colour, 2, cv::LINE_AA);
    }
  }
  // The legend, top right inside the plot: a swatch and the name of each series.
  constexpr int kRow = 22, kSwatch = 24;
  int widest = 0;
  for (const LineSeries& series : chart.series) {
    widest = std::max(widest, drawing::TextSize(series.name, kTickScale).width);
  }
  const int legend_left = plot.x + plot.width - widest - kSwatch - 24;
  cv::rectangle(
      image, {legend_left - 8, plot.y + 4},
      {plot.x + plot.width - 8, plot.y + 8 + static_cast<int>(chart.series.size()) * kRow},
      drawing::kPaper, cv::FILLED);
  for (size_t k = 0; k < chart.series.size(); ++k) {
    const int y = plot.y + 16 + static_cast<int>(k) * kRow;
    cv::rectangle(image, {legend_left, y - 3}, {legend_left + kSwatch - 1, y + 2},
                  chart.series[k].colour, cv::FILLED);
    drawing::DrawText(image, chart.series[k].name, legend_left + kSwatch + 8, y + 5, kTickScale);
  }
  DrawAxisLines(image, axes);
  return image;
}

}  // namespace depth_hints
