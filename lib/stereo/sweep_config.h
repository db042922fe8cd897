// The SGM parameter sweep: which OpenCV StereoSGBM settings make the candidate disparities.
// Plain values: safe to share between threads.
#pragma once

#include <string>
#include <vector>

namespace depth_hints {

// Parameters that differ between the sweep's settings.
struct SweepSetting {
  int block_size = 3;
  int num_disparities = 64;
};

// Parameters shared by all settings of a sweep (the reference's values by default).
struct SgbmCommonParams {
  int min_disparity = 0;
  int p1 = 36;   // 3*3*4: fixed, not derived from block_size
  int p2 = 288;  // 3*3*32
  int disp12_max_diff = 0;
  int pre_filter_cap = 63;
  int uniqueness_ratio = 10;
  int speckle_window_size = 100;
  int speckle_range = 16;
};

struct SweepConfig {
  std::vector<SweepSetting> settings;
  SgbmCommonParams common;

  // The reference's 12 settings: block_size in {1,2,3} (outer), num_disparities in
  // {64,96,128,160} (inner); setting index k = 4*block + disparities.
  static SweepConfig Reference();
};

// Parses "1x64,1x96,3x160" (block_size x num_disparities, comma separated).
// Throws std::invalid_argument naming the bad item.
std::vector<SweepSetting> ParseSweepSettings(const std::string& text);
std::string FormatSweepSettings(const std::vector<SweepSetting>& settings);

}  // namespace depth_hints
