#include "eval/report_fields.h"

#include <cmath>

namespace depth_hints {

nlohmann::json JsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace depth_hints
