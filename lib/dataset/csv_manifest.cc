#include "dataset/csv_manifest.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "dataset/csv.h"
#include "dataset/input_text.h"
#include "dataset/manifest_lines.h"
#include "dataset/split_list.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

enum class Column { kId, kLeft, kRight, kFx, kBaseline, kDoffs };
constexpr std::array<std::pair<const char*, Column>, 6> kColumns = {
    {{"id", Column::kId},
     {"left", Column::kLeft},
     {"right", Column::kRight},
     {"fx", Column::kFx},
     {"baseline", Column::kBaseline},
     {"doffs", Column::kDoffs}}};
constexpr Column kRequiredColumns[] = {Column::kId, Column::kLeft, Column::kRight};

const char* ColumnName(Column column) {
  for (const auto& [name, value] : kColumns) {
    if (value == column) return name;
  }
  return "?";
}

// The column each header field names; throws naming the manifest and line on a bad header.
std::vector<Column> ParseHeader(const std::vector<std::string>& names, const std::string& path,
                                int line_number) {
  std::vector<Column> columns;
  for (const std::string& name : names) {
    const auto known = std::find_if(kColumns.begin(), kColumns.end(),
                                    [&name](const auto& column) { return name == column.first; });
    if (known == kColumns.end()) {
      throw std::runtime_error(fmt::format(
          "{}:{}: unknown column '{}' in the header (the columns are id, left, right and "
          "optionally fx, baseline, doffs)",
          path, line_number, ShortText(name)));
    }
    if (std::find(columns.begin(), columns.end(), known->second) != columns.end()) {
      throw std::runtime_error(
          fmt::format("{}:{}: column '{}' appears twice in the header", path, line_number, name));
    }
    columns.push_back(known->second);
  }
  for (const Column required : kRequiredColumns) {
    if (std::find(columns.begin(), columns.end(), required) == columns.end()) {
      throw std::runtime_error(
          fmt::format("{}:{}: the header has no '{}' column (it needs id, left and right)", path,
                      line_number, ColumnName(required)));
    }
  }
  return columns;
}

// The calibration fields of a CSV line: an unset calibration when fx and baseline are empty; on a
// problem returns false and sets *error.
bool ParseCalibration(const std::string& fx, const std::string& baseline, const std::string& doffs,
                      std::optional<StereoCalibration>* result, std::string* error) {
  result->reset();
  if (fx.empty() && baseline.empty()) {
    if (!doffs.empty()) {
      *error = "doffs is given without fx and baseline";
      return false;
    }
    return true;
  }
  if (fx.empty() != baseline.empty()) {
    *error = fx.empty() ? "baseline is given without fx" : "fx is given without baseline";
    return false;
  }
  StereoCalibration calibration;
  for (auto [name, text, value] : {std::tuple{"fx", &fx, &calibration.fx},
                                   std::tuple{"baseline", &baseline, &calibration.baseline}}) {
    const std::optional<double> parsed = ParseNumber(*text);
    if (!parsed || *parsed <= 0.0) {
      *error = fmt::format("{} '{}' is not a positive number", name, *text);
      return false;
    }
    *value = *parsed;
  }
  if (!doffs.empty()) {
    const std::optional<double> value = ParseNumber(doffs);
    if (!value) {
      *error = fmt::format("doffs '{}' is not a number", doffs);
      return false;
    }
    calibration.doffs = *value;
  }
  const std::string problem = CalibrationProblem(calibration);
  if (!problem.empty()) {
    *error = fmt::format("fx '{}', baseline '{}', doffs '{}': {}", fx, baseline, doffs, problem);
    return false;
  }
  *result = calibration;
  return true;
}

}  // namespace

StereoManifest ReadStereoManifest(const std::string& path) {
  const std::string bytes = ReadWholeFile(path, "stereo manifest");
  StereoManifest manifest;
  manifest.source = path;
  manifest.sha256 = Sha256Hex(bytes);
  const fs::path folder = fs::path(path).parent_path();

  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  std::istringstream lines(bytes.compare(0, kByteOrderMark.size(), kByteOrderMark) == 0
                               ? bytes.substr(kByteOrderMark.size())
                               : bytes);
  std::vector<Column> columns;
  std::map<std::string, int> line_of_id;
  std::string text;
  for (int line_number = 1; std::getline(lines, text); ++line_number) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (TrimBlanks(text).empty()) continue;
    std::string error;
    const size_t nul = text.find('\0');
    if (nul != std::string::npos && !columns.empty()) {
      manifest.lines.push_back(MakeLine(
          line_number, text, std::nullopt,
          fmt::format("{}:{}: the line holds a NUL byte (column {})", path, line_number, nul + 1)));
      continue;
    }
    const std::optional<std::vector<std::string>> fields = SplitCsvRecord(text, &error);
    if (columns.empty()) {
      if (!fields) {
        throw std::runtime_error(fmt::format("{}:{}: header: {}", path, line_number, error));
      }
      columns = ParseHeader(*fields, path, line_number);
      continue;
    }
    std::optional<ManifestPair> pair;  // set once the line's id is known
    const auto bad = [&](const std::string& problem) {
      manifest.lines.push_back(MakeLine(line_number, text, std::move(pair),
                                        fmt::format("{}:{}: {}", path, line_number, problem)));
    };
    if (!fields) {
      bad(error);
      continue;
    }
    if (fields->size() != columns.size()) {
      bad(fields->size() < columns.size()
              ? fmt::format("missing column '{}' (the line has {} fields, the header {})",
                            ColumnName(columns[fields->size()]), fields->size(), columns.size())
              : fmt::format("{} fields, but the header has {} columns", fields->size(),
                            columns.size()));
      continue;
    }
    std::map<Column, std::string> field;
    for (size_t i = 0; i < columns.size(); ++i) field[columns[i]] = (*fields)[i];
    const std::string& id = field[Column::kId];
    if (id.empty()) {
      bad("empty 'id'");
      continue;
    }
    const std::string unsafe = UnsafeNameReason(id);
    if (!unsafe.empty()) {
      bad(fmt::format("id '{}' cannot be a folder name: {}", ShortText(id), unsafe));
      continue;
    }
    const auto [previous, is_new] = line_of_id.emplace(id, line_number);
    if (!is_new) {
      bad(fmt::format("id '{}' is already used on line {}", ShortText(id), previous->second));
      continue;
    }
    pair.emplace();
    pair->sequence = id;
    for (const Column column : {Column::kLeft, Column::kRight}) {
      if (field[column].empty()) continue;
      (column == Column::kLeft ? pair->left_path : pair->right_path) =
          AbsoluteNormal(folder / field[column]);
    }
    if (field[Column::kLeft].empty() || field[Column::kRight].empty()) {
      bad(fmt::format("empty '{}'", field[Column::kLeft].empty() ? "left" : "right"));
      continue;
    }
    if (!ParseCalibration(field[Column::kFx], field[Column::kBaseline], field[Column::kDoffs],
                          &pair->calibration, &error)) {
      bad(error);
      continue;
    }
    error = CheckImagesReadable(*pair);
    if (!error.empty()) {
      bad(error);
      continue;
    }
    manifest.lines.push_back(MakeLine(line_number, text, std::move(pair), ""));
  }
  if (columns.empty()) {
    throw std::runtime_error(
        fmt::format("{}: no header row (expected id,left,right[,fx,baseline[,doffs]])", path));
  }
  return manifest;
}

}  // namespace depth_hints
