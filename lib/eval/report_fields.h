// Single values of the evaluation reports: JSON numbers with NaN as null (their CSV fields are
// dataset/csv.h's CsvField).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace depth_hints {

// `value`, or null when it is not finite.
nlohmann::json JsonNumber(double value);

}  // namespace depth_hints
