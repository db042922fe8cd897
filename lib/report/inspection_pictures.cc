#include "report/inspection_pictures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <stdexcept>

#include "dataset/input_text.h"
#include "image/image_io.h"
#include "report/bar_chart.h"
#include "report/base_image.h"
#include "report/hint_picture.h"
#include "report/inspection_report.h"
#include "report/report_table.h"
#include "store/store_attributes.h"
#include "util/output_file.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

constexpr char kImagesFolder[] = "images";
// Disparity histogram bars: this many px each.
constexpr int kDisparityBinPx = 4;

// Styles of index.html: no fonts, scripts or images from elsewhere.
constexpr char kStyle[] = R"(
body { font-family: sans-serif; margin: 24px; color: #222; background: #fafafa; }
h1 { font-size: 22px; } h2 { font-size: 17px; margin-top: 28px; }
p.header { margin: 2px 0; font-family: monospace; }
p.note { margin: 2px 0 6px; color: #555; font-size: 13px; }
table { border-collapse: collapse; font-size: 13px; background: #fff; }
th, td { border: 1px solid #ccc; padding: 3px 8px; }
th { background: #eee; } td.n { text-align: right; font-family: monospace; }
.charts img { width: 640px; max-width: 100%; margin: 8px 8px 8px 0; border: 1px solid #ccc; }
figure { margin: 16px 0; } figcaption { font-family: monospace; margin-bottom: 4px; }
figure img { max-width: 100%; border: 1px solid #ccc; }
#render-check { color: #555; font-size: 13px; }
)";

// Counts the pictures the browser could decode and says so on the page (and to a test).
constexpr char kRenderCheck[] = R"(
window.addEventListener('load', function () {
  var images = Array.prototype.slice.call(document.images);
  var shown = images.filter(function (i) { return i.complete && i.naturalWidth > 0; });
  var check = document.getElementById('render-check');
  check.textContent = shown.length + ' of ' + images.length + ' pictures shown';
  check.setAttribute('data-shown', String(shown.length));
  check.setAttribute('data-total', String(images.length));
});
)";

void WritePng(const fs::path& path, const cv::Mat& picture, const OutputRule& rule,
              WrittenPictures* written) {
  depth_hints::WritePng(path.string(), picture, rule);
  written->pictures.push_back(path.string());
}

// "<row>-<drive>-<frame>-<side>.png": unique per row, safe in any file system.
std::string SheetFileName(size_t row, const ImageId& id) {
  std::string drive = id.sequence.substr(id.sequence.rfind('/') + 1);
  std::replace_if(
      drive.begin(), drive.end(),
      [](char c) { return !std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-'; },
      '_');
  return fmt::format("{:06d}-{}-{}-{}.png", row, drive, FrameFileStem(id.frame),
                     SideLetter(id.side));
}

std::vector<std::string> SettingNames(const SweepConfig& sweep) {
  std::vector<std::string> names;
  for (const SweepSetting& setting : sweep.settings)
    names.push_back(FormatSweepSettings({setting}));
  return names;
}

cv::Mat CoverageChart(const StoreInspection& inspection) {
  BarChart chart;
  chart.title = fmt::format("Coverage of the {} done images", inspection.all.done);
  chart.x_label = "coverage: share of the image's pixels with a hint";
  chart.y_label = "images";
  for (const size_t count : inspection.coverage_histogram) {
    chart.values.push_back(static_cast<double>(count));
  }
  for (int i = 0; i <= kCoverageBins; ++i) {
    chart.edge_labels.push_back(fmt::format("{:g}", static_cast<double>(i) / kCoverageBins));
  }
  return DrawBarChart(chart);
}

cv::Mat SettingChart(const StoreInspection& inspection) {
  const std::vector<std::string> names = SettingNames(inspection.attributes.sweep);
  BarChart chart;
  chart.title = "Share of the hinted pixels won by each sweep setting";
  chart.x_label = "sweep setting: block size x number of disparities";
  chart.y_label = "share of hinted pixels";
  chart.y_unit = "%";
  chart.bar_labels = names;
  chart.value_labels = names.size() <= 24;
  for (size_t k = 0; k < names.size(); ++k) {
    chart.values.push_back(100.0 * inspection.all.counts.SettingShare(k));
    chart.colours.push_back(SettingColour(k, names.size()));
  }
  return DrawBarChart(chart);
}

cv::Mat DisparityChart(const StoreInspection& inspection) {
  const PixelCounts& counts = inspection.all.counts;
  const size_t raw_per_bin = static_cast<size_t>(kDisparityBinPx) * kDisparityScale;
  const size_t bins =
      std::max<size_t>(1, (counts.raw_disparity.size() + raw_per_bin - 1) / raw_per_bin);
  BarChart chart;
  chart.title =
      fmt::format("Disparity of the hints (px at {}x{})", inspection.attributes.camera.width,
                  inspection.attributes.camera.height);
  chart.x_label = "disparity in px (depth falls as it grows)";
  chart.y_label = "share of hinted pixels";
  chart.y_unit = "%";
  chart.values.assign(bins, 0.0);
  for (size_t raw = 1; raw < counts.raw_disparity.size(); ++raw) {
    chart.values[raw / raw_per_bin] += counts.raw_disparity[raw];
  }
  for (double& value : chart.values) {
    value = counts.hints > 0 ? 100.0 * value / static_cast<double>(counts.hints) : 0.0;
  }
  for (size_t i = 0; i <= bins; ++i)
    chart.edge_labels.push_back(std::to_string(i * kDisparityBinPx));
  return DrawBarChart(chart);
}

std::string ImageSubtitle(const ImageScore& score) {
  return fmt::format(
      "row {}: coverage {:.4f}, holes {:.1f}% in the blind band and {:.1f}% "
      "elsewhere",
      score.row, score.coverage, 100 * score.band_hole_share, 100 * score.other_hole_share);
}

// The score of `row` from the inspection's lists.
const ImageScore* FindScore(const StoreInspection& inspection, size_t row) {
  for (const std::vector<ImageScore>* list :
       {&inspection.chosen, &inspection.lowest_coverage, &inspection.most_holes_elsewhere}) {
    for (const ImageScore& score : *list) {
      if (score.row == row) return &score;
    }
  }
  return nullptr;
}

struct Sheet {
  std::string file;  // relative to the report folder
  std::string caption;
  std::string name;
  std::string confidence;  // the curves' summary; empty without a confidence
};

// Each drawn image's confidence curves in a table; none without a confidence.
std::vector<ReportTable> ConfidenceTables(const StoreInspection& inspection,
                                          const std::vector<Sheet>& sheets) {
  if (inspection.attributes.confidence_scale.empty()) return {};
  ReportTable table;
  table.title = "Confidence";
  table.note = "Each sheet shows the image's per-pixel confidence (" +
               ShortText(inspection.attributes.confidence_scale) +
               ") and, where the image has ground truth, its sparsification curves: the mean error "
               "of the pixels kept as the least confident are removed, against the oracle that "
               "removes the largest errors first; AUSE is the area between them (0 = the "
               "confidence orders the pixels as their errors do).";
  table.columns = {"image", "sparsification"};
  for (const Sheet& sheet : sheets) table.rows.push_back({sheet.name, sheet.confidence});
  return {table};
}

std::string IndexHtml(const StoreInspection& inspection, const std::vector<std::string>& charts,
                      const std::vector<Sheet>& sheets,
                      const std::vector<ReportTable>& evaluation_tables) {
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>Hint store {}</title>\n<style>{}</style>\n</head>\n<body>\n<h1>Hint store {}</h1>\n",
      EscapeHtml(fs::path(inspection.path).filename().string()), kStyle,
      EscapeHtml(fs::path(inspection.path).filename().string()));
  for (const std::string& line : InspectionHeader(inspection)) {
    html += fmt::format("<p class=\"header\">{}</p>\n", EscapeHtml(line));
  }
  html += "<p id=\"render-check\">pictures not checked yet</p>\n";
  html +=
      "<p class=\"note\">The pictures are the PNG files in this folder, beside index.html: "
      "keep or share the folder as a whole.</p>\n";
  std::vector<ReportTable> group_tables = InspectionGroupTables(inspection);
  group_tables.insert(group_tables.end(), evaluation_tables.begin(), evaluation_tables.end());
  std::vector<ReportTable> image_tables = InspectionImageTables(inspection);
  for (ReportTable& table : ConfidenceTables(inspection, sheets)) {
    image_tables.push_back(std::move(table));
  }
  const std::string images_title = fmt::format("Images ({})", sheets.size());
  html += "<nav><h2 id=\"contents\">Contents</h2>\n<ul>\n";
  const auto entry = [&html](const std::string& title) {
    html += fmt::format("<li><a href=\"#{}\">{}</a></li>\n", HtmlAnchor(title), EscapeHtml(title));
  };
  for (const ReportTable& table : group_tables) entry(table.title);
  entry("Charts");
  for (const ReportTable& table : image_tables) entry(table.title);
  entry(images_title);
  html += "</ul></nav>\n";
  for (const ReportTable& table : group_tables) html += FormatTableHtml(table);
  html += "<h2 id=\"charts\">Charts</h2>\n<div class=\"charts\">\n";
  for (const std::string& chart : charts) {
    html += fmt::format("<img src=\"{}\" alt=\"{}\">\n", EscapeHtml(chart), EscapeHtml(chart));
  }
  html += "</div>\n";
  for (const ReportTable& table : image_tables) html += FormatTableHtml(table);
  html += fmt::format("<h2 id=\"{}\">{}</h2>\n", HtmlAnchor(images_title), images_title);
  for (const Sheet& sheet : sheets) {
    html +=
        fmt::format("<figure><figcaption>{}</figcaption><img src=\"{}\" alt=\"{}\"></figure>\n",
                    EscapeHtml(sheet.caption), EscapeHtml(sheet.file), EscapeHtml(sheet.caption));
  }
  html += fmt::format("<script>{}</script>\n</body>\n</html>\n", kRenderCheck);
  return html;
}

}  // namespace

std::vector<size_t> PictureRows(const StoreInspection& inspection) {
  std::vector<size_t> rows;
  const auto add = [&rows](const std::vector<ImageScore>& scores) {
    for (const ImageScore& score : scores) {
      if (score.status == ImageStatus::kDone &&
          std::find(rows.begin(), rows.end(), score.row) == rows.end()) {
        rows.push_back(score.row);
      }
    }
  };
  if (!inspection.chosen.empty()) {
    add(inspection.chosen);
  } else {
    add(inspection.lowest_coverage);
    add(inspection.most_holes_elsewhere);
  }
  return rows;
}

WrittenPictures WriteInspectionPictures(const HintStoreReader& store,
                                        const StoreInspection& inspection,
                                        const PictureOptions& options) {
  const fs::path dir(options.dir);
  OutputRule rule;  // the folder is this job's: its files are replaced, an input never
  rule.job = JobIdentity("inspect", store.path());
  rule.overwrite = true;
  FileSet inputs;
  inputs.Add(store.path(), "the store");
  rule.inputs = &inputs;
  ClaimOutputFolder(options.dir, rule.job, options.overwrite);
  std::error_code error;
  fs::create_directories(dir / kImagesFolder, error);
  if (error) {
    throw std::runtime_error(fmt::format("cannot create the picture folder {}: {}",
                                         (dir / kImagesFolder).string(), error.message()));
  }
  WrittenPictures written;
  const std::vector<std::string> charts = {"coverage_histogram.png", "setting_usage.png",
                                           "disparity_histogram.png"};
  WritePng(dir / charts[0], CoverageChart(inspection), rule, &written);
  WritePng(dir / charts[1], SettingChart(inspection), rule, &written);
  WritePng(dir / charts[2], DisparityChart(inspection), rule, &written);

  BaseImageFinder finder(store, options.kitti_root);
  const std::vector<std::string> names = SettingNames(inspection.attributes.sweep);
  std::vector<Sheet> sheets;
  for (const size_t row : options.rows) {
    const ImageRecord& record = store.record(row);
    const std::string name = ToString(record.id);
    cv::Mat input;
    std::string missing;
    const BaseImage input_path = finder.Find(row);
    if (!input_path.path) {
      missing = input_path.error;
    } else {
      inputs.Add(*input_path.path, "an input image");
      try {
        input = ReadRgbImage(*input_path.path);
      } catch (const ImageError& image_error) {
        missing = image_error.what();
      }
    }
    if (!missing.empty()) written.warnings.push_back(fmt::format("{}: {}", name, missing));
    const ImageScore* score = FindScore(inspection, row);
    const std::string subtitle = score
                                     ? ImageSubtitle(*score)
                                     : fmt::format("row {}: coverage {:.4f}", row, record.coverage);
    const std::string file = std::string(kImagesFolder) + "/" + SheetFileName(row, record.id);
    SheetExtras extras;
    std::string confidence;
    if (store.HasConfidence()) {
      extras.confidence_scale = store.confidence_scale();
      ConfidenceCurves curves;
      if (options.confidence_curves) {
        curves = options.confidence_curves(row);
      } else {
        curves.summary = "no sparsification curves: no ground truth was given";
      }
      confidence = curves.summary;
      extras.charts_note = curves.summary;
      extras.charts = std::move(curves.charts);
    }
    WritePng(dir / file,
             HintSheet(name, subtitle, input, missing, store.ReadHint(row), names, extras), rule,
             &written);
    sheets.push_back({file, name + " - " + subtitle, name, confidence});
  }

  written.index_html = (dir / "index.html").string();
  WriteOutputFile(written.index_html,
                  IndexHtml(inspection, charts, sheets, options.evaluation_tables), rule);
  return written;
}

}  // namespace depth_hints
