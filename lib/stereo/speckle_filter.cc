#include "stereo/speckle_filter.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace depth_hints {
namespace {

bool Joined(int a, int b, int max_difference) { return std::abs(a - b) <= max_difference; }

// The first x in [from, end) where flags[x] (0 or 1) is `value`, else end; eight bytes at a
// time, as runs and the gaps between them are mostly long.
int NextFlag(const uint8_t* flags, uint8_t value, int from, int end) {
  const uint64_t flip = value != 0 ? 0 : 0x0101010101010101ULL;  // looks for ones
  int x = from;
  for (; x + 8 <= end; x += 8) {
    uint64_t word;
    std::memcpy(&word, flags + x, sizeof(word));
    word ^= flip;
    if (word != 0) return x + __builtin_ctzll(word) / 8;  // little endian: first byte lowest
  }
  while (x < end && flags[x] != value) ++x;
  return x;
}

// Splits each row into runs: maximal stretches of pixels other than new_value in which each
// pixel is joined to the next.
void FindRuns(const cv::Mat& disparity, int16_t new_value, int max_difference,
              SpeckleWorkspace* w) {
  const int width = disparity.cols;
  w->run_begin.clear();
  w->run_end.clear();
  w->row_first_run.assign(1, 0);
  w->valid.resize(width);
  w->boundary.resize(width);
  uint8_t* valid = w->valid.data();
  uint8_t* boundary = w->boundary.data();  // 1 where a run cannot go on from x - 1 to x
  for (int y = 0; y < disparity.rows; ++y) {
    const int16_t* row = disparity.ptr<int16_t>(y);
    valid[0] = row[0] != new_value;
    boundary[0] = 1;
    for (int x = 1; x < width; ++x) {  // plain loops, so that the compiler vectorises them
      valid[x] = row[x] != new_value;
    }
    for (int x = 1; x < width; ++x) {
      boundary[x] = (valid[x] & valid[x - 1] & Joined(row[x], row[x - 1], max_difference)) ^ 1;
    }
    for (int x = NextFlag(valid, 1, 0, width); x < width; x = NextFlag(valid, 1, x, width)) {
      w->run_begin.push_back(x);
      x = NextFlag(boundary, 1, x + 1, width);
      w->run_end.push_back(x);
    }
    w->row_first_run.push_back(static_cast<int32_t>(w->run_begin.size()));
  }
}

int32_t Root(std::vector<int32_t>& parent, int32_t run) {
  while (parent[run] != run) {
    parent[run] = parent[parent[run]];  // path halving
    run = parent[run];
  }
  return run;
}

void Join(SpeckleWorkspace* w, int32_t a, int32_t b) {
  a = Root(w->parent, a);
  b = Root(w->parent, b);
  if (a == b) return;
  if (w->pixels[a] < w->pixels[b]) std::swap(a, b);
  w->parent[b] = a;
  w->pixels[a] += w->pixels[b];
}

// Joins the runs of row y - 1 and row y that overlap in a column whose two pixels are joined.
void JoinRows(const cv::Mat& disparity, int y, int max_difference, SpeckleWorkspace* w) {
  const int16_t* above = disparity.ptr<int16_t>(y - 1);
  const int16_t* row = disparity.ptr<int16_t>(y);
  int32_t a = w->row_first_run[y - 1];
  int32_t b = w->row_first_run[y];
  const int32_t a_last = w->row_first_run[y], b_last = w->row_first_run[y + 1];
  while (a < a_last && b < b_last) {
    const int begin = std::max(w->run_begin[a], w->run_begin[b]);
    const int end = std::min(w->run_end[a], w->run_end[b]);
    for (int x = begin; x < end; ++x) {
      if (Joined(row[x], above[x], max_difference)) {
        Join(w, a, b);
        break;
      }
    }
    if (w->run_end[a] < w->run_end[b]) {
      ++a;
    } else {
      ++b;
    }
  }
}

}  // namespace

void FilterSpeckles(cv::Mat& disparity, int16_t new_value, int max_region_pixels,
                    int max_difference, SpeckleWorkspace* workspace) {
  if (disparity.type() != CV_16SC1) {
    throw std::invalid_argument("FilterSpeckles needs a CV_16SC1 disparity map");
  }
  SpeckleWorkspace* w = workspace;
  FindRuns(disparity, new_value, max_difference, w);
  const auto runs = static_cast<int32_t>(w->run_begin.size());
  w->parent.resize(runs);
  w->pixels.resize(runs);
  for (int32_t run = 0; run < runs; ++run) {
    w->parent[run] = run;
    w->pixels[run] = w->run_end[run] - w->run_begin[run];
  }
  for (int y = 1; y < disparity.rows; ++y) JoinRows(disparity, y, max_difference, w);
  for (int y = 0; y < disparity.rows; ++y) {
    int16_t* row = disparity.ptr<int16_t>(y);
    for (int32_t run = w->row_first_run[y]; run < w->row_first_run[y + 1]; ++run) {
      if (w->pixels[Root(w->parent, run)] > max_region_pixels) continue;
      std::fill(row + w->run_begin[run], row + w->run_end[run], new_value);
    }
  }
}

}  // namespace depth_hints
