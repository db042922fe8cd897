#include "report/drawing.h"

#include <opencv2/imgproc.hpp>

namespace depth_hints::drawing {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

}  // namespace

cv::Size TextSize(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline);
}

void DrawText(cv::Mat& image, const std::string& text, int left, int baseline, double scale,
              const cv::Scalar& colour, int thickness) {
  cv::putText(image, text, {left, baseline}, kFont, scale, colour, thickness, cv::LINE_AA);
}

void DrawCentredText(cv::Mat& image, const std::string& text, int centre, int baseline,
                     double scale, const cv::Scalar& colour, int thickness) {
  DrawText(image, text, centre - TextSize(text, scale, thickness).width / 2, baseline, scale,
           colour, thickness);
}

int DrawWrappedText(cv::Mat& image, const std::string& text, int left, int first_baseline,
                    int width, double scale, const cv::Scalar& colour) {
  const int line_height = TextSize("Ay", scale).height * 2;
  int baseline = first_baseline;
  size_t start = 0;
  while (start < text.size()) {
    // The longest prefix that fits, preferring to end after a space or a slash.
    size_t end = start + 1, good_break = std::string::npos;
    while (end < text.size() &&
           TextSize(text.substr(start, end + 1 - start), scale).width <= width) {
      if (text[end] == ' ' || text[end] == '/') good_break = end + 1;
      ++end;
    }
    if (end < text.size() && good_break != std::string::npos) end = good_break;
    DrawText(image, text.substr(start, end - start), left, baseline, scale, colour);
    baseline += line_height;
    start = end;
    while (start < text.size() && text[start] == ' ') ++start;
  }
  return baseline;
}

void DrawVerticalText(cv::Mat& image, const std::string& text, int centre_x, int centre_y,
                      double scale, const cv::Scalar& colour, int thickness) {
  int descent = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &descent);
  cv::Mat strip(size.height + descent + 4, size.width + 4, image.type());
  const cv::Rect target_guess(centre_x - strip.rows / 2, centre_y - strip.cols / 2, strip.rows,
                              strip.cols);
  const cv::Rect target = target_guess & cv::Rect(0, 0, image.cols, image.rows);
  if (target != target_guess) return;  // would not fit: leave the picture as it is
  // Draw on a copy of the background turned the other way, then turn it back into place.
  cv::rotate(image(target), strip, cv::ROTATE_90_CLOCKWISE);
  cv::putText(strip, text, {2, size.height + 2}, kFont, scale, colour, thickness, cv::LINE_AA);
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  turned.copyTo(image(target));
}

}  // namespace depth_hints::drawing
