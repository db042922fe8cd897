// CSV fields as RFC 4180 writes them, for the manifests the project reads and the reports it
// writes: one record of a line split into fields, and one field quoted when it must be.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace depth_hints {

// One CSV record of a single line: fields split on commas outside double quotes ("" is a quote
// inside quotes), unquoted fields trimmed of blanks. Returns nullopt and sets *error on a broken
// quote.
std::optional<std::vector<std::string>> SplitCsvRecord(std::string_view line, std::string* error);

// `text` as one CSV field: quoted (quotes doubled) when it holds a comma, a quote, a carriage
// return or a line feed; else as it is.
std::string CsvField(const std::string& text);

}  // namespace depth_hints
