// Bar and line charts for the inspect report, drawn with OpenCV on the same axes: title,
// labelled axes, ticks, grid.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace depth_hints {

struct BarChart {
  std::string title;
  std::string x_label, y_label;
  std::string y_unit;          // appended to y tick and bar value labels ("%")
  std::vector<double> values;  // bar heights, >= 0
  // Either one label per bar, written under its middle (categories), or one per bar edge,
  // values.size() + 1 of them (histogram bins), written under every edge that has room.
  std::vector<std::string> bar_labels, edge_labels;
  std::vector<cv::Scalar> colours;  // BGR per bar; empty: all the same
  bool value_labels = false;        // write each bar's value above it
};

// The chart as a BGR picture of `size`. Throws std::invalid_argument when the labels or colours
// do not match the values.
cv::Mat DrawBarChart(const BarChart& chart, cv::Size size = {960, 520});

// One line of a LineChart: points (x[i], y[i]) joined in order; a non-finite y leaves a gap.
struct LineSeries {
  std::string name;  // in the legend
  std::vector<double> x, y;
  cv::Scalar colour;  // BGR
};

struct LineChart {
  std::string title;
  std::string x_label, y_label;
  std::string x_unit, y_unit;  // appended to the tick labels ("%")
  double x_scale = 1.0;        // tick labels show x * x_scale (100 for shares shown in %)
  std::vector<LineSeries> series;
};

// The chart as a BGR picture of `size`: the y axis from 0 (values >= 0), the x axis over the
// points' range, a legend of the series' names. Throws std::invalid_argument for no series, a
// series whose x and y differ in length, or no finite point.
cv::Mat DrawLineChart(const LineChart& chart, cv::Size size = {960, 520});

}  // namespace depth_hints
