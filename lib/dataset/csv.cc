#include "dataset/csv.h"

#include <fmt/format.h>

#include <algorithm>

#include "dataset/manifest_lines.h"

namespace depth_hints {

std::optional<std::vector<std::string>> SplitCsvRecord(std::string_view line, std::string* error) {
  std::vector<std::string> fields;
  size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      const size_t opening = i++;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        field += line[i++];
      }
      if (!closed) {
        *error = fmt::format("the quote opened at column {} is not closed", opening + 1);
        return std::nullopt;
      }
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',') {
        *error = fmt::format("text after the closing quote at column {}", i + 1);
        return std::nullopt;
      }
    } else {
      const size_t comma = std::min(line.find(',', i), line.size());
      field = std::string(TrimBlanks(line.substr(i, comma - i)));
      i = comma;
    }
    fields.push_back(std::move(field));
    if (i >= line.size()) return fields;
    ++i;  // the comma
  }
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

}  // namespace depth_hints
