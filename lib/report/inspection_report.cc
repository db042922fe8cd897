#include "report/inspection_report.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "dataset/input_text.h"
#include "store/store_attributes.h"

namespace depth_hints {
namespace {

using nlohmann::json;

constexpr double kDistributionPercentiles[] = {5, 25, 50, 75, 95};

std::string SettingName(const SweepSetting& setting) { return FormatSweepSettings({setting}); }

// A sequence "<date>/<drive>" as its drive folder, which names the date too.
std::string ShortSequence(const std::string& sequence) {
  const size_t slash = sequence.rfind('/');
  return slash == std::string::npos ? sequence : sequence.substr(slash + 1);
}

std::string Fraction(double value) { return fmt::format("{:.4f}", value); }
std::string Percent(double share) { return fmt::format("{:.1f}%", 100.0 * share); }
std::string Pixels(double raw) { return fmt::format("{:.1f}", raw / kDisparityScale); }
std::string Depth(double depth) { return fmt::format("{:.2f}", depth); }

std::vector<const GroupStatistics*> Groups(const StoreInspection& inspection) {
  std::vector<const GroupStatistics*> groups = {&inspection.all};
  for (const GroupStatistics& sequence : inspection.sequences) groups.push_back(&sequence);
  return groups;
}

double MeanDepth(const PixelCounts& counts, const HintCamera& camera) {
  double sum = 0;
  for (size_t raw = 1; raw < counts.raw_disparity.size(); ++raw) {
    sum += static_cast<double>(camera.DepthFromRawDisparity(static_cast<int16_t>(raw))) *
           counts.raw_disparity[raw];
  }
  return counts.hints > 0 ? sum / static_cast<double>(counts.hints) : 0.0;
}

ReportTable CoverageTable(const StoreInspection& inspection) {
  ReportTable table;
  table.title = "Images and coverage";
  table.note = "coverage: share of an image's pixels that have a hint, over its done images";
  table.columns = {"sequence", "images", "done", "failed", "pending", "mean", "min"};
  for (const double percent : kCoveragePercentiles)
    table.columns.push_back(fmt::format("p{}", percent));
  table.columns.push_back("max");
  for (const GroupStatistics* group : Groups(inspection)) {
    std::vector<std::string> row = {ShortSequence(group->name), std::to_string(group->images),
                                    std::to_string(group->done), std::to_string(group->failed),
                                    std::to_string(group->pending)};
    const CoverageSummary& coverage = group->coverage;
    if (group->done == 0) {
      row.resize(table.columns.size(), "-");
    } else {
      row.push_back(Fraction(coverage.mean));
      row.push_back(Fraction(coverage.min));
      for (const double value : coverage.percentiles) row.push_back(Fraction(value));
      row.push_back(Fraction(coverage.max));
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

ReportTable HolesTable(const StoreInspection& inspection) {
  const HintCamera& camera = inspection.attributes.camera;
  ReportTable table;
  table.title = "Holes and distributions";
  table.note = fmt::format(
      "holes: share of pixels without a hint, in the blind band ({} columns) and elsewhere; "
      "disparity in px at {}x{}; depth in the store's units (baseline {}; x5.4 is about metres "
      "on KITTI)",
      inspection.blind_band_columns, camera.width, camera.height, camera.baseline);
  table.columns = {"sequence", "holes band", "holes elsewhere", "disp mean", "disp p5",
                   "disp p50", "disp p95",   "depth p5",        "depth p50", "depth p95"};
  for (const GroupStatistics* group : Groups(inspection)) {
    const PixelCounts& counts = group->counts;
    std::vector<std::string> row = {ShortSequence(group->name)};
    if (counts.pixels == 0) {
      row.resize(table.columns.size(), "-");
    } else {
      row.push_back(Percent(counts.BandHoleShare()));
      row.push_back(Percent(counts.OtherHoleShare()));
      row.push_back(Pixels(counts.MeanRawDisparity()));
      for (const double percent : {5.0, 50.0, 95.0}) {
        row.push_back(Pixels(counts.RawDisparityPercentile(percent)));
      }
      for (const double percent : {5.0, 50.0, 95.0}) {
        row.push_back(Depth(DepthPercentile(counts, camera, percent)));
      }
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

ReportTable SettingsTable(const StoreInspection& inspection) {
  const std::vector<SweepSetting>& settings = inspection.attributes.sweep.settings;
  ReportTable table;
  table.title = "Sweep settings: share of the hinted pixels each one won";
  table.note =
      "settings are block size x number of disparities; a pixel is won by the first "
      "setting with the lowest warp loss";
  // OpenCV's StereoSGBM uses only blockSize / 2: settings equal in that and in the disparity
  // count are one matcher, and the later of them never wins a pixel.
  std::vector<std::string> equal;
  for (size_t later = 0; later < settings.size(); ++later) {
    for (size_t first = 0; first < later; ++first) {
      if (settings[first].block_size / 2 == settings[later].block_size / 2 &&
          settings[first].num_disparities == settings[later].num_disparities) {
        equal.push_back(
            fmt::format("{} = {}", SettingName(settings[later]), SettingName(settings[first])));
        break;
      }
    }
  }
  if (!equal.empty()) {
    table.note += fmt::format(
        "; {} (OpenCV's SGBM uses only blockSize / 2, so these are the same matcher and the "
        "later one shows 0 %)",
        fmt::join(equal, ", "));
  }
  table.columns = {"sequence"};
  for (const SweepSetting& setting : settings) table.columns.push_back(SettingName(setting));
  for (const GroupStatistics* group : Groups(inspection)) {
    std::vector<std::string> row = {ShortSequence(group->name)};
    for (size_t k = 0; k < settings.size(); ++k) {
      row.push_back(group->counts.hints > 0 ? Percent(group->counts.SettingShare(k)) : "-");
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

ReportTable ImagesTable(std::string title, std::string note,
                        const std::vector<ImageScore>& images) {
  ReportTable table;
  table.title = std::move(title);
  table.note = std::move(note);
  table.columns = {"row",        "image",           "status",   "coverage",
                   "holes band", "holes elsewhere", "file read"};
  for (const ImageScore& image : images) {
    const bool done = image.status == ImageStatus::kDone;
    table.rows.push_back({std::to_string(image.row), ToString(image.id), StatusName(image.status),
                          done ? Fraction(image.coverage) : "-",
                          done ? Percent(image.band_hole_share) : "-",
                          done ? Percent(image.other_hole_share) : "-",
                          image.image_path.empty() ? "-" : image.image_path});
  }
  return table;
}

ReportTable FailedTable(const StoreInspection& inspection) {
  ReportTable table;
  table.title = "Failed images";
  table.note =
      inspection.all.failed > inspection.failed.size()
          ? fmt::format("the first {} of {}", inspection.failed.size(), inspection.all.failed)
          : "";
  table.columns = {"row", "image", "error"};
  for (const ImageScore& image : inspection.failed) {
    table.rows.push_back({std::to_string(image.row), SplitLineText(image.id), image.error});
  }
  return table;
}

json CountsJson(const PixelCounts& counts, const StoreInspection& inspection) {
  const HintCamera& camera = inspection.attributes.camera;
  json settings = json::array();
  for (size_t k = 0; k < inspection.attributes.sweep.settings.size(); ++k) {
    settings.push_back({{"setting", SettingName(inspection.attributes.sweep.settings[k])},
                        {"pixels", counts.SettingShare(k) > 0 ? counts.setting_pixels[k] : 0},
                        {"share", counts.SettingShare(k)}});
  }
  json disparity = {{"mean", counts.MeanRawDisparity() / kDisparityScale}};
  json depth = {{"mean", MeanDepth(counts, camera)}};
  for (const double percent : kDistributionPercentiles) {
    const std::string key = fmt::format("p{}", percent);
    disparity[key] = static_cast<double>(counts.RawDisparityPercentile(percent)) / kDisparityScale;
    depth[key] = DepthPercentile(counts, camera, percent);
  }
  std::vector<uint64_t> per_pixel(counts.raw_disparity.size() / kDisparityScale, 0);
  for (size_t raw = 0; raw < counts.raw_disparity.size(); ++raw) {
    per_pixel[std::min(raw / kDisparityScale, per_pixel.size() - 1)] += counts.raw_disparity[raw];
  }
  disparity["histogram_1px"] = per_pixel;
  return {{"pixels", counts.pixels},
          {"hint_pixels", counts.hints},
          {"blind_band",
           {{"pixels", counts.band_pixels},
            {"holes", counts.band_holes},
            {"hole_share", counts.BandHoleShare()}}},
          {"elsewhere",
           {{"pixels", counts.other_pixels},
            {"holes", counts.other_holes},
            {"hole_share", counts.OtherHoleShare()}}},
          {"settings", settings},
          {"disparity_px", disparity},
          {"depth", depth}};
}

json GroupJson(const GroupStatistics& group, const StoreInspection& inspection) {
  json coverage = {
      {"mean", group.coverage.mean}, {"min", group.coverage.min}, {"max", group.coverage.max}};
  for (size_t i = 0; i < group.coverage.percentiles.size(); ++i) {
    coverage[fmt::format("p{}", kCoveragePercentiles[i])] = group.coverage.percentiles[i];
  }
  return {{"name", group.name},
          {"images", group.images},
          {"done", group.done},
          {"failed", group.failed},
          {"pending", group.pending},
          {"coverage", coverage},
          {"hints", CountsJson(group.counts, inspection)}};
}

json ImagesJson(const std::vector<ImageScore>& images) {
  json list = json::array();
  for (const ImageScore& image : images) {
    json entry = {{"row", image.row},
                  {"image", SplitLineText(image.id)},
                  {"status", StatusName(image.status)}};
    if (image.status == ImageStatus::kDone) {
      entry["coverage"] = image.coverage;
      entry["blind_band_hole_share"] = image.band_hole_share;
      entry["elsewhere_hole_share"] = image.other_hole_share;
    }
    if (!image.error.empty()) entry["error"] = image.error;
    if (!image.image_path.empty()) entry["image_path"] = image.image_path;
    list.push_back(entry);
  }
  return list;
}

}  // namespace

double DepthPercentile(const PixelCounts& counts, const HintCamera& camera, double percent) {
  if (counts.hints == 0) return 0.0;
  // Depth falls as disparity grows: the p-th depth is the (100 - p)-th disparity.
  const int raw = counts.RawDisparityPercentile(100.0 - percent);
  return camera.DepthFromRawDisparity(static_cast<int16_t>(std::max(raw, 1)));
}

// "images read: 20 .png, 4 .jpg" (of done images), or that the store does not record them.
std::string ImageFilesLine(const StoreInspection& inspection) {
  std::vector<std::string> kinds;
  size_t unrecorded = 0;
  for (const auto& [extension, count] : inspection.image_extensions) {
    if (extension.empty()) {
      unrecorded += count;
    } else {
      kinds.push_back(fmt::format("{} {}", count, extension));
    }
  }
  if (unrecorded > 0) {
    kinds.push_back(fmt::format("{} not recorded (a store before schema 3)", unrecorded));
  }
  if (kinds.empty()) return "image files read: none (no done image)";
  return fmt::format("image files read: {} (per image: --image, --json)", fmt::join(kinds, ", "));
}

std::vector<std::string> InspectionHeader(const StoreInspection& inspection) {
  const StoreAttributes& attributes = inspection.attributes;
  const GroupStatistics& all = inspection.all;
  // The text attributes come from the file, which can hold megabytes in one: each is cut.
  return {
      fmt::format("hint store {}", inspection.path),
      fmt::format("{} images ({} done, {} failed, {} pending) in {} sequence{}, hints {}x{}",
                  all.images, all.done, all.failed, all.pending, inspection.sequences.size(),
                  inspection.sequences.size() == 1 ? "" : "s", attributes.camera.width,
                  attributes.camera.height),
      fmt::format("sweep of {} settings: {}", attributes.sweep.settings.size(),
                  FormatSweepSettings(attributes.sweep.settings)),
      fmt::format("made by depth-hints {} from {} (split {})", ShortText(attributes.tool_version),
                  ShortText(attributes.source_root), ShortText(attributes.split_path)),
      ImageFilesLine(inspection),
      fmt::format("blind band: the first {} columns of left images, the last {} of right ones, "
                  "where not every setting can match (none can in the first {})",
                  inspection.blind_band_columns, inspection.blind_band_columns,
                  BlindColumns(attributes.sweep, attributes.camera.width))};
}

std::vector<ReportTable> InspectionGroupTables(const StoreInspection& inspection) {
  return {CoverageTable(inspection), HolesTable(inspection), SettingsTable(inspection)};
}

std::vector<ReportTable> InspectionImageTables(const StoreInspection& inspection) {
  std::vector<ReportTable> tables;
  tables.push_back(ImagesTable("Lowest coverage", "done images with the fewest hints",
                               inspection.lowest_coverage));
  tables.push_back(ImagesTable("Most holes outside the blind band",
                               "done images with the largest share of holes where the matchers "
                               "can see",
                               inspection.most_holes_elsewhere));
  if (!inspection.failed.empty()) tables.push_back(FailedTable(inspection));
  if (!inspection.chosen.empty()) {
    tables.push_back(ImagesTable("Chosen images", "", inspection.chosen));
  }
  return tables;
}

std::string InspectionText(const StoreInspection& inspection) {
  std::string text;
  for (const std::string& line : InspectionHeader(inspection)) text += line + '\n';
  for (const auto& tables :
       {InspectionGroupTables(inspection), InspectionImageTables(inspection)}) {
    for (const ReportTable& table : tables) text += '\n' + FormatTableText(table);
  }
  return text;
}

std::string InspectionJson(const StoreInspection& inspection) {
  const StoreAttributes& attributes = inspection.attributes;
  json sweep = json::array();
  for (const SweepSetting& setting : attributes.sweep.settings)
    sweep.push_back(SettingName(setting));
  json sequences = json::array();
  for (const GroupStatistics& sequence : inspection.sequences) {
    sequences.push_back(GroupJson(sequence, inspection));
  }
  const json document = {
      {"store", inspection.path},
      {"hint_size", {attributes.camera.width, attributes.camera.height}},
      {"sweep", sweep},
      {"source_root", attributes.source_root},
      {"split_path", attributes.split_path},
      {"tool_version", attributes.tool_version},
      {"image_extensions", inspection.image_extensions},
      {"blind_band_columns", inspection.blind_band_columns},
      {"all", GroupJson(inspection.all, inspection)},
      {"sequences", sequences},
      {"coverage_histogram", {{"bins", kCoverageBins}, {"images", inspection.coverage_histogram}}},
      {"lowest_coverage", ImagesJson(inspection.lowest_coverage)},
      {"most_holes_elsewhere", ImagesJson(inspection.most_holes_elsewhere)},
      {"failed", ImagesJson(inspection.failed)},
      {"chosen", ImagesJson(inspection.chosen)}};
  return document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + '\n';
}

std::string InspectionCsv(const StoreInspection& inspection) {
  const HintCamera& camera = inspection.attributes.camera;
  const std::vector<SweepSetting>& settings = inspection.attributes.sweep.settings;
  ReportTable table;
  table.columns = {"group", "images", "done", "failed", "pending", "coverage_mean", "coverage_min"};
  for (const double percent : kCoveragePercentiles) {
    table.columns.push_back(fmt::format("coverage_p{}", percent));
  }
  table.columns.insert(table.columns.end(),
                       {"coverage_max", "hole_share_blind_band", "hole_share_elsewhere",
                        "disparity_px_mean", "disparity_px_p50", "depth_mean", "depth_p50"});
  for (const SweepSetting& setting : settings) {
    table.columns.push_back("share_" + SettingName(setting));
  }
  for (const GroupStatistics* group : Groups(inspection)) {
    const PixelCounts& counts = group->counts;
    std::vector<std::string> row = {group->name, std::to_string(group->images),
                                    std::to_string(group->done), std::to_string(group->failed),
                                    std::to_string(group->pending)};
    const auto number = [&row](double value) { row.push_back(fmt::format("{:.6g}", value)); };
    number(group->coverage.mean);
    number(group->coverage.min);
    for (size_t i = 0; i < std::size(kCoveragePercentiles); ++i) {
      number(i < group->coverage.percentiles.size() ? group->coverage.percentiles[i] : 0.0);
    }
    number(group->coverage.max);
    number(counts.BandHoleShare());
    number(counts.OtherHoleShare());
    number(counts.MeanRawDisparity() / kDisparityScale);
    number(static_cast<double>(counts.RawDisparityPercentile(50)) / kDisparityScale);
    number(MeanDepth(counts, camera));
    number(DepthPercentile(counts, camera, 50));
    for (size_t k = 0; k < settings.size(); ++k) number(counts.SettingShare(k));
    table.rows.push_back(std::move(row));
  }
  return FormatTableCsv(table);
}

}  // namespace depth_hints
