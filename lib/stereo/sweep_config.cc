#include "stereo/sweep_config.h"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>

namespace depth_hints {

SweepConfig SweepConfig::Reference() {
  SweepConfig config;
  for (int block_size : {1, 2, 3}) {
    for (int num_disparities : {64, 96, 128, 160}) {
      config.settings.push_back({block_size, num_disparities});
    }
  }
  return config;
}

std::vector<SweepSetting> ParseSweepSettings(const std::string& text) {
  std::vector<SweepSetting> settings;
  if (!text.empty() && text.back() == ',') {
    throw std::invalid_argument(fmt::format("bad sweep '{}': trailing comma", text));
  }
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    SweepSetting setting;
    char separator = 0;
    std::string rest;
    std::stringstream fields(item);
    if (!(fields >> setting.block_size >> separator >> setting.num_disparities) ||
        separator != 'x' || (fields >> rest)) {
      throw std::invalid_argument(
          fmt::format("bad sweep setting '{}': expected BLOCKxDISPARITIES, e.g. 3x128", item));
    }
    if (setting.block_size < 1 || setting.block_size > 11) {
      throw std::invalid_argument(
          fmt::format("bad sweep setting '{}': block size must be 1..11", item));
    }
    if (setting.num_disparities <= 0 || setting.num_disparities % 16 != 0) {
      throw std::invalid_argument(fmt::format(
          "bad sweep setting '{}': disparities must be a positive multiple of 16", item));
    }
    settings.push_back(setting);
  }
  if (settings.empty() || settings.size() > 254) {
    throw std::invalid_argument("a sweep needs 1 to 254 settings");
  }
  return settings;
}

std::string FormatSweepSettings(const std::vector<SweepSetting>& settings) {
  std::string text;
  for (const SweepSetting& setting : settings) {
    if (!text.empty()) text += ',';
    text += fmt::format("{}x{}", setting.block_size, setting.num_disparities);
  }
  return text;
}

}  // namespace depth_hints
