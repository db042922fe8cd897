// Internal to the report: text drawn the same way on every picture (anti-aliased Hershey
// simplex, dark on light unless told otherwise).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace depth_hints::drawing {

const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kPaper(255, 255, 255);
const cv::Scalar kFaint(200, 200, 200);

// The size of `text` at `scale` (Hershey simplex, `thickness`), without the descent.
cv::Size TextSize(const std::string& text, double scale, int thickness = 1);
// Draws `text` with its left end at `left` and its baseline at `baseline`.
void DrawText(cv::Mat& image, const std::string& text, int left, int baseline, double scale,
              const cv::Scalar& colour = kInk, int thickness = 1);
// Draws `text` centred on x = `centre`.
void DrawCentredText(cv::Mat& image, const std::string& text, int centre, int baseline,
                     double scale, const cv::Scalar& colour = kInk, int thickness = 1);
// Draws `text` in lines no wider than `width`, broken at spaces and slashes (mid-word when a
// word alone is too wide), the first baseline at `first_baseline`; returns the baseline a next
// line would have.
int DrawWrappedText(cv::Mat& image, const std::string& text, int left, int first_baseline,
                    int width, double scale, const cv::Scalar& colour = kInk);
// Draws `text` turned 90 degrees counter-clockwise (read bottom to top), centred on
// (centre_x, centre_y).
void DrawVerticalText(cv::Mat& image, const std::string& text, int centre_x, int centre_y,
                      double scale, const cv::Scalar& colour = kInk, int thickness = 1);

}  // namespace depth_hints::drawing
