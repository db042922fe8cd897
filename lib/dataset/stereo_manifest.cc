#include "dataset/stereo_manifest.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "dataset/calibration.h"
#include "dataset/input_text.h"
#include "dataset/kitti_layout.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

std::string ReadWholeFile(const std::string& path, const char* what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw std::runtime_error(
        fmt::format("cannot read {} {}: {}", what, path, std::strerror(errno)));
  }
  std::stringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) throw std::runtime_error(fmt::format("cannot read {} {}", what, path));
  return buffer.str();
}

std::string_view TrimBlanks(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// One CSV record of a single line: fields split on commas outside double quotes, unquoted
// fields trimmed of blanks. Returns nullopt and sets *error on a broken quote.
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

// Why the image file `path` cannot be read ("missing left image ..."), or empty when it can.
std::string UnreadableReason(const char* side, const std::string& path) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error && error != std::errc::no_such_file_or_directory) {
    return fmt::format("{} image {} cannot be read: {}", side, path, error.message());
  }
  if (!fs::exists(status)) return fmt::format("missing {} image {}", side, path);
  if (!fs::is_regular_file(status)) return fmt::format("{} image {} is not a file", side, path);
  if (::access(path.c_str(), R_OK) != 0) {
    return fmt::format("{} image {} cannot be read: {}", side, path, std::strerror(errno));
  }
  return {};
}

// A finite number filling all of `text`.
std::optional<double> ParseNumber(std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// Parses the calibration fields of a CSV line; on a problem returns nullopt and sets *error.
std::optional<std::optional<StereoCalibration>> ParseCalibration(const std::string& fx,
                                                                 const std::string& baseline,
                                                                 const std::string& doffs,
                                                                 std::string* error) {
  if (fx.empty() && baseline.empty()) {
    if (!doffs.empty()) {
      *error = "doffs is given without fx and baseline";
      return std::nullopt;
    }
    return std::optional<StereoCalibration>();
  }
  if (fx.empty() != baseline.empty()) {
    *error = fx.empty() ? "baseline is given without fx" : "fx is given without baseline";
    return std::nullopt;
  }
  StereoCalibration calibration;
  for (auto [name, text, value] : {std::tuple{"fx", &fx, &calibration.fx},
                                   std::tuple{"baseline", &baseline, &calibration.baseline}}) {
    const std::optional<double> parsed = ParseNumber(*text);
    if (!parsed || *parsed <= 0.0) {
      *error = fmt::format("{} '{}' is not a positive number", name, *text);
      return std::nullopt;
    }
    *value = *parsed;
  }
  if (!doffs.empty()) {
    const std::optional<double> value = ParseNumber(doffs);
    if (!value) {
      *error = fmt::format("doffs '{}' is not a number", doffs);
      return std::nullopt;
    }
    calibration.doffs = *value;
  }
  const std::string problem = CalibrationProblem(calibration);
  if (!problem.empty()) {
    *error = fmt::format("fx '{}', baseline '{}', doffs '{}': {}", fx, baseline, doffs, problem);
    return std::nullopt;
  }
  return std::optional<StereoCalibration>(calibration);
}

// How manifests spell paths: absolute and lexically normal.
std::string AbsoluteNormal(const fs::path& path) {
  return fs::absolute(path).lexically_normal().string();
}

// The error for the first of the pair's images that cannot be read, or empty.
std::string CheckImagesReadable(const ManifestPair& pair) {
  for (const auto& [side, path] :
       {std::pair{"left", &pair.left_path}, std::pair{"right", &pair.right_path}}) {
    const std::string reason = UnreadableReason(side, *path);
    if (!reason.empty()) return reason;
  }
  if (pair.left_path == pair.right_path) {
    return fmt::format("left and right are the same file {}", pair.left_path);
  }
  return {};
}

ManifestLine MakeLine(int line_number, std::string text, std::optional<ManifestPair> pair,
                      std::string error) {
  ManifestLine line;
  line.line_number = line_number;
  line.text = EscapeText(text);
  line.pair = std::move(pair);
  line.error = std::move(error);
  return line;
}

// A scanned pair, bad when an image cannot be read.
ManifestLine ScannedLine(ManifestPair pair) {
  const std::string unsafe = UnsafeNameReason(pair.sequence);
  std::string error = unsafe.empty() ? CheckImagesReadable(pair)
                                     : fmt::format("{}: the name cannot be a folder name: {}",
                                                   pair.left_path, unsafe);
  std::string name = pair.sequence;
  return MakeLine(0, std::move(name), std::move(pair), std::move(error));
}

// Hash of what a scan found: one "name,left,right" line per pair (errors included).
std::string ListingSha256(const std::vector<ManifestLine>& lines) {
  std::string listing;
  for (const ManifestLine& line : lines) {
    if (line.good()) {
      listing += fmt::format("{},{},{}\n", line.pair->sequence, line.pair->left_path,
                             line.pair->right_path);
    } else {
      listing += line.error + "\n";
    }
  }
  return Sha256Hex(listing);
}

// Middlebury calib.txt: "key=value" lines; cam0 is "[f 0 cx; 0 f cy; 0 0 1]", baseline in mm.
StereoCalibration ReadMiddleburyCalibration(const std::string& path) {
  std::map<std::string, std::string> values;
  std::istringstream lines(ReadWholeFile(path, "Middlebury calibration"));
  std::string text;
  while (std::getline(lines, text)) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const size_t equals = text.find('=');
    if (equals == std::string::npos) continue;
    values[std::string(TrimBlanks(std::string_view(text).substr(0, equals)))] =
        std::string(TrimBlanks(std::string_view(text).substr(equals + 1)));
  }
  const auto value = [&](const char* key) -> std::string_view {
    const auto found = values.find(key);
    if (found == values.end()) throw std::runtime_error(fmt::format("{}: no '{}='", path, key));
    return std::string_view(found->second);
  };
  const auto number = [&](const char* key, std::string_view text) {
    const std::optional<double> parsed = ParseNumber(TrimBlanks(text));
    if (!parsed) {
      throw std::runtime_error(fmt::format("{}: {} '{}' is not a number", path, key, text));
    }
    return *parsed;
  };
  // The focal length is the first entry of the cam0 matrix.
  std::string_view camera = value("cam0");
  if (camera.empty() || camera.front() != '[') {
    throw std::runtime_error(
        fmt::format("{}: cam0 '{}' is not a [f 0 cx; ...] matrix", path, camera));
  }
  camera = TrimBlanks(camera.substr(1));
  StereoCalibration calibration;
  calibration.fx = number("cam0 focal length", camera.substr(0, camera.find_first_of(" \t;]")));
  calibration.baseline = number("baseline", value("baseline")) / 1000.0;
  calibration.doffs = number("doffs", value("doffs"));
  if (!CalibrationProblem(calibration).empty()) {
    throw std::runtime_error(fmt::format("{}: focal length {}, baseline {} mm, doffs {}: {}", path,
                                         calibration.fx, calibration.baseline * 1000.0,
                                         calibration.doffs, CalibrationProblem(calibration)));
  }
  return calibration;
}

// KITTI's rectified colour pair (cameras 2 and 3) from a calib_cam_to_cam file; nullopt unless
// both it and its calib_velo_to_cam exist (ReadKittiCalibration reads both). Throws
// CalibrationError naming the file.
std::optional<StereoCalibration> ReadKittiStereoCalibration(const fs::path& cam_to_cam,
                                                            const fs::path& velo_to_cam) {
  std::error_code error;
  if (!fs::exists(cam_to_cam, error) || !fs::exists(velo_to_cam, error)) return std::nullopt;
  const KittiCalibration kitti = ReadKittiCalibration(cam_to_cam.string(), velo_to_cam.string());
  StereoCalibration calibration;
  calibration.fx = kitti.FocalLength(Side::kLeft);
  calibration.baseline = kitti.Baseline();
  calibration.doffs = kitti.Projection(Side::kRight)(0, 2) - kitti.Projection(Side::kLeft)(0, 2);
  const std::string problem = CalibrationProblem(calibration);
  if (!problem.empty()) {
    throw CalibrationError(fmt::format("{}: the colour pair's calibration cannot be used: {}",
                                       cam_to_cam.string(), problem));
  }
  return calibration;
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
    const auto calibration = ParseCalibration(field[Column::kFx], field[Column::kBaseline],
                                              field[Column::kDoffs], &error);
    if (!calibration) {
      bad(error);
      continue;
    }
    pair->calibration = *calibration;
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

const std::vector<StereoLayoutInfo>& StereoLayouts() {
  static const std::vector<StereoLayoutInfo> layouts = {
      {StereoLayout::kKittiRaw, "kitti-raw",
       "KITTI raw: <root>/<date>/<drive>/image_02|03/data/<frame>.png|jpg, images from --split"},
      {StereoLayout::kKitti2015, "kitti-2015",
       "KITTI 2015 stereo: <root>/training|testing/image_2|image_3/<name>.png"},
      {StereoLayout::kMiddlebury2014, "middlebury-2014",
       "Middlebury 2014: every <root>/.../<scene>/ with im0.png, im1.png (calib.txt)"}};
  return layouts;
}

std::optional<StereoLayout> FindStereoLayout(std::string_view name) {
  for (const StereoLayoutInfo& info : StereoLayouts()) {
    if (name == info.name) return info.layout;
  }
  return std::nullopt;
}

const char* StereoLayoutName(StereoLayout layout) {
  for (const StereoLayoutInfo& info : StereoLayouts()) {
    if (info.layout == layout) return info.name;
  }
  return "?";
}

namespace {
constexpr std::string_view kLayoutListingSeparator = " layout of ";
}  // namespace

std::string LayoutListing(StereoLayout layout, const std::string& root) {
  return std::string(StereoLayoutName(layout)) + std::string(kLayoutListingSeparator) + root;
}

std::optional<StereoLayout> LayoutOfListing(const std::string& listing) {
  const size_t separator = listing.find(kLayoutListingSeparator);
  if (separator == std::string::npos) return std::nullopt;
  return FindStereoLayout(std::string_view(listing).substr(0, separator));
}

StereoManifest KittiRawManifest(const std::string& root, const SplitList& split,
                                ImageExtension extension) {
  StereoManifest manifest;
  manifest.source = root;
  manifest.sha256 = split.sha256;
  // Per recording day: its calibration, or why it cannot be read.
  struct DayCalibration {
    std::optional<StereoCalibration> calibration;
    std::string error;
  };
  std::map<std::string, DayCalibration> calibration_of_day;
  for (const SplitLine& split_line : split.lines) {
    if (!split_line.id) {
      manifest.lines.push_back(MakeLine(split_line.line_number, split_line.text, std::nullopt,
                                        fmt::format("{}: {}", split.path, split_line.error)));
      continue;
    }
    const ImageId& id = *split_line.id;
    ManifestPair pair;
    pair.sequence = id.sequence;
    pair.frame = id.frame;
    pair.only_side = id.side;
    std::string error;
    for (const Side camera : {Side::kLeft, Side::kRight}) {
      const FoundImage found = FindKittiImageFile(root, id.sequence, id.frame, camera, extension);
      const std::string stem = KittiImageStem(root, id.sequence, id.frame, camera);
      if (!found.path && error.empty()) {
        error = found.error;
        for (const char* suffix : {".png", ".jpg"}) {  // a link to nothing, or a loop
          std::error_code link_error;
          if (fs::is_symlink(fs::symlink_status(stem + suffix, link_error))) {
            error = UnreadableReason(camera == Side::kLeft ? "left" : "right", stem + suffix);
            break;
          }
        }
      }
      (camera == Side::kLeft ? pair.left_path : pair.right_path) =
          AbsoluteNormal(found.path ? *found.path : stem + ".png");
    }
    if (error.empty()) error = CheckImagesReadable(pair);
    if (error.empty()) {
      const std::string day = id.sequence.substr(0, id.sequence.find('/'));
      const auto [known, is_new] = calibration_of_day.try_emplace(day);
      DayCalibration& day_calibration = known->second;
      if (is_new) {
        const fs::path folder = fs::path(root) / day;
        try {
          day_calibration.calibration = ReadKittiStereoCalibration(
              folder / "calib_cam_to_cam.txt", folder / "calib_velo_to_cam.txt");
        } catch (const CalibrationError& bad_calibration) {
          day_calibration.error = bad_calibration.what();
        }
      }
      error = day_calibration.error;
      pair.calibration = day_calibration.calibration;
    }
    if (!error.empty()) {
      error = fmt::format("{}:{}: '{}': {}", split.path, split_line.line_number,
                          ShortText(split_line.text), error);
    }
    manifest.lines.push_back(
        MakeLine(split_line.line_number, split_line.text, std::move(pair), std::move(error)));
  }
  return manifest;
}

StereoManifest Kitti2015Manifest(const std::string& root) {
  StereoManifest manifest;
  manifest.source = root;
  bool any_split = false;
  for (const char* split : {"training", "testing"}) {
    const fs::path left_folder = fs::path(root) / split / "image_2";
    std::error_code error;
    if (!fs::is_directory(left_folder, error)) continue;
    any_split = true;
    std::vector<fs::path> left_images;
    for (const auto& entry : fs::directory_iterator(left_folder, error)) {
      if (entry.path().extension() == ".png") left_images.push_back(entry.path());
    }
    std::sort(left_images.begin(), left_images.end());
    for (const fs::path& left : left_images) {
      ManifestPair pair;
      pair.sequence = fmt::format("{}/{}", split, left.stem().string());
      pair.left_path = AbsoluteNormal(left);
      pair.right_path = AbsoluteNormal(fs::path(root) / split / "image_3" / left.filename());
      // Calibration files are per scene: <split>/calib_*/<scene>.txt for <scene>_10.png.
      const std::string scene = left.stem().string().substr(0, left.stem().string().find('_'));
      try {
        pair.calibration = ReadKittiStereoCalibration(
            fs::path(root) / split / "calib_cam_to_cam" / (scene + ".txt"),
            fs::path(root) / split / "calib_velo_to_cam" / (scene + ".txt"));
      } catch (const CalibrationError& bad_calibration) {
        std::string name = pair.sequence;
        manifest.lines.push_back(
            MakeLine(0, std::move(name), std::move(pair), bad_calibration.what()));
        continue;
      }
      manifest.lines.push_back(ScannedLine(std::move(pair)));
    }
  }
  if (!any_split) {
    throw std::runtime_error(fmt::format(
        "{} is not a KITTI 2015 folder: it has neither training/image_2 nor testing/image_2",
        root));
  }
  manifest.sha256 = ListingSha256(manifest.lines);
  return manifest;
}

StereoManifest Middlebury2014Manifest(const std::string& root) {
  std::error_code error;
  if (!fs::is_directory(root, error)) {
    throw std::runtime_error(fmt::format("Middlebury root {} is not a readable folder", root));
  }
  std::vector<fs::path> scenes;
  if (fs::exists(fs::path(root) / "im0.png", error)) scenes.push_back(fs::path(root) / "");
  for (auto it = fs::recursive_directory_iterator(root, error);
       it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (it->is_directory(error) && fs::exists(it->path() / "im0.png", error)) {
      scenes.push_back(it->path());
    }
  }
  std::sort(scenes.begin(), scenes.end());
  StereoManifest manifest;
  manifest.source = root;
  for (const fs::path& scene : scenes) {
    ManifestPair pair;
    const std::string relative = scene.lexically_relative(root).generic_string();
    pair.sequence = relative == "."
                        ? fs::path(AbsoluteNormal(scene)).parent_path().filename().string()
                        : relative;
    pair.left_path = AbsoluteNormal(scene / "im0.png");
    pair.right_path = AbsoluteNormal(scene / "im1.png");
    const fs::path calibration = scene / "calib.txt";
    if (fs::exists(calibration, error)) {
      try {
        pair.calibration = ReadMiddleburyCalibration(calibration.string());
      } catch (const std::runtime_error& bad_calibration) {
        std::string name = pair.sequence;
        manifest.lines.push_back(
            MakeLine(0, std::move(name), std::move(pair), bad_calibration.what()));
        continue;
      }
    }
    manifest.lines.push_back(ScannedLine(std::move(pair)));
  }
  if (manifest.lines.empty()) {
    throw std::runtime_error(
        fmt::format("{} holds no Middlebury 2014 scene (a folder with im0.png and im1.png)", root));
  }
  manifest.sha256 = ListingSha256(manifest.lines);
  return manifest;
}

}  // namespace depth_hints
