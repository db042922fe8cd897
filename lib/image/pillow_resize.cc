#include "image/pillow_resize.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "image/resample_kernels.h"

// Pillow's arithmetic, which this file reproduces step by step (libImaging/Resample.c):
// weights are computed in double, normalised to sum 1, rounded half away from zero to
// fixed point with 22 fractional bits (32 bits less 8 for the value and 2 for overshoot),
// accumulated in int32 from a rounding half, and the sum shifted and clipped to 0..255.
// The horizontal pass writes 8-bit values, which the vertical pass reads.

namespace depth_hints {

namespace resample_kernels {

const Kernels& KernelsFor(KernelIsa isa) {
  return KernelCopy(isa, baseline::kKernels, DEPTH_HINTS_AVX2_COPY(avx2::kKernels));
}

}  // namespace resample_kernels

namespace {

using resample_kernels::kPrecisionBits;
constexpr double kLanczosSupport = 3.0;
constexpr double kPi = 3.14159265358979323846;  // M_PI, as Pillow uses

double Sinc(double x) {
  if (x == 0.0) return 1.0;
  x = x * kPi;
  return std::sin(x) / x;
}

double Lanczos3(double x) {
  return (-kLanczosSupport <= x && x < kLanczosSupport) ? Sinc(x) * Sinc(x / 3) : 0.0;
}

// For one direction: output index i is the weighted sum of inputs first[i] .. first[i] +
// count[i] - 1 with the fixed-point weights weights[i * stride ...].
struct FilterTable {
  std::vector<int> first;
  std::vector<int> count;
  int stride = 0;
  std::vector<int32_t> weights;
};

FilterTable MakeLanczosTable(int in_size, int out_size) {
  // Pillow passes the source box as float and the scale as double.
  const double scale = static_cast<double>(static_cast<float>(in_size)) / out_size;
  const double filter_scale = std::max(scale, 1.0);
  const double support = kLanczosSupport * filter_scale;
  const double inverse_filter_scale = 1.0 / filter_scale;

  FilterTable table;
  table.stride = static_cast<int>(std::ceil(support)) * 2 + 1;
  table.first.resize(out_size);
  table.count.resize(out_size);
  table.weights.assign(static_cast<size_t>(out_size) * table.stride, 0);
  std::vector<double> w(table.stride);
  for (int i = 0; i < out_size; ++i) {
    const double center = (i + 0.5) * scale;
    const int first = std::max(static_cast<int>(center - support + 0.5), 0);
    const int last = std::min(static_cast<int>(center + support + 0.5), in_size);
    const int count = last - first;
    double sum = 0.0;
    for (int j = 0; j < count; ++j) {
      w[j] = Lanczos3((j + first - center + 0.5) * inverse_filter_scale);
      sum += w[j];
    }
    int32_t* fixed = &table.weights[static_cast<size_t>(i) * table.stride];
    for (int j = 0; j < count; ++j) {
      const double normalised = sum != 0.0 ? w[j] / sum : w[j];
      fixed[j] = static_cast<int32_t>(normalised < 0 ? -0.5 + normalised * (1 << kPrecisionBits)
                                                     : 0.5 + normalised * (1 << kPrecisionBits));
    }
    table.first[i] = first;
    table.count[i] = count;
  }
  return table;
}

// Resamples along y: dst row i is made from src rows table.first[i] - src_first_row onwards.
void ResampleColumns(const resample_kernels::Kernels& kernels, const cv::Mat& src,
                     int src_first_row, const FilterTable& table, cv::Mat& dst) {
  for (int y = 0; y < dst.rows; ++y) {
    kernels.weighted_sum(src.ptr<uint8_t>(table.first[y] - src_first_row), src.step[0],
                         &table.weights[static_cast<size_t>(y) * table.stride], table.count[y],
                         3 * dst.cols, dst.ptr<uint8_t>(y));
  }
}

// Resamples along x to table.first.size() columns. Strips of rows are transposed so that the
// strip's pixel columns are contiguous and ResampleColumns vectorises across the strip.
cv::Mat ResampleRows(const resample_kernels::Kernels& kernels, const cv::Mat& src,
                     const FilterTable& table) {
  constexpr int kStripRows = 32;
  const int out_width = static_cast<int>(table.first.size());
  cv::Mat out(src.rows, out_width, CV_8UC3);
  cv::Mat columns;
  cv::Mat resized_columns(out_width, kStripRows, CV_8UC3);
  for (int r0 = 0; r0 < src.rows; r0 += kStripRows) {
    const int rows = std::min(kStripRows, src.rows - r0);
    cv::transpose(src.rowRange(r0, r0 + rows), columns);
    cv::Mat resized = resized_columns.colRange(0, rows);
    ResampleColumns(kernels, columns, 0, table, resized);
    cv::transpose(resized, out.rowRange(r0, r0 + rows));
  }
  return out;
}

// The table of in_size -> out_size, made once per thread for the sizes it last used (a job's
// images mostly share one size; the table's sines cost a fifth of a resize).
std::shared_ptr<const FilterTable> LanczosTable(int in_size, int out_size) {
  constexpr size_t kKept = 4;
  struct Entry {
    int in_size, out_size;
    std::shared_ptr<const FilterTable> table;
  };
  thread_local std::vector<Entry> recent;
  for (const Entry& entry : recent) {
    if (entry.in_size == in_size && entry.out_size == out_size) return entry.table;
  }
  if (recent.size() == kKept) recent.erase(recent.begin());
  recent.push_back({in_size, out_size,
                    std::make_shared<const FilterTable>(MakeLanczosTable(in_size, out_size))});
  return recent.back().table;
}

}  // namespace

cv::Mat PillowLanczosResize(const cv::Mat& rgb, cv::Size size, KernelIsa isa) {
  if (rgb.empty() || rgb.type() != CV_8UC3) {
    throw std::invalid_argument("PillowLanczosResize: the image must be non-empty CV_8UC3");
  }
  if (size.width <= 0 || size.height <= 0) {
    throw std::invalid_argument("PillowLanczosResize: the size must be positive, got " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  }
  if (size == rgb.size()) return rgb.clone();

  // Like Pillow, a dimension that does not change is not resampled, and the horizontal pass
  // covers only the rows the vertical pass reads.
  const resample_kernels::Kernels& kernels = resample_kernels::KernelsFor(isa);
  const std::shared_ptr<const FilterTable> vertical_table = LanczosTable(rgb.rows, size.height);
  const FilterTable& vertical = *vertical_table;
  const int row_begin = vertical.first.front();
  const int row_end = vertical.first.back() + vertical.count.back();
  cv::Mat rows = rgb.rowRange(row_begin, row_end);
  if (size.width != rgb.cols) {
    rows = ResampleRows(kernels, rows, *LanczosTable(rgb.cols, size.width));
  }
  if (size.height == rgb.rows) return rows;

  cv::Mat out(size, CV_8UC3);
  ResampleColumns(kernels, rows, row_begin, vertical, out);
  return out;
}

}  // namespace depth_hints
