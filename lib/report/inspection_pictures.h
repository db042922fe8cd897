// The inspect report as pictures and one page: charts of coverage, setting usage and disparity,
// a sheet per picked image (see HintSheet; with the store's confidence, its map and the curves
// the caller gives), and index.html showing them all with the tables and a contents list (the
// PNGs referenced relatively beside it, no script or style from elsewhere).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "report/bar_chart.h"
#include "report/report_table.h"
#include "report/store_inspection.h"
#include "store/hint_store_reader.h"

namespace depth_hints {

// The sparsification curves of one image's confidence, made by the caller from ground truth:
// charts with a one-line summary of their figures, or no charts and a summary saying why.
struct ConfidenceCurves {
  std::vector<LineChart> charts;
  std::string summary;
};
using ConfidenceCurvesOf = std::function<ConfidenceCurves(size_t row)>;

struct PictureOptions {
  std::string dir;           // created if missing; this job's (ClaimOutputFolder)
  bool overwrite = false;    // write into a folder holding other files too (--overwrite)
  std::string kitti_root;    // where the input images are; empty: the store's source_root
  std::vector<size_t> rows;  // the images to draw (see PictureRows)
  // For a store with /hints/confidence, the curves of a row; empty: none are drawn (the sheets
  // and the page say that no ground truth was given).
  ConfidenceCurvesOf confidence_curves;
  // Tables made elsewhere (evaluate's scores against ground truth), shown on the page after the
  // store's own tables, each listed in its contents.
  std::vector<ReportTable> evaluation_tables;
};

struct WrittenPictures {
  std::string index_html;
  std::vector<std::string> pictures;  // every PNG written
  std::vector<std::string> warnings;  // one line per picked image that could not be drawn fully
};

// The rows to draw: the chosen images with a hint when any were chosen, else the lowest-coverage
// and most-holes images, each once.
std::vector<size_t> PictureRows(const StoreInspection& inspection);

// Writes DIR/coverage_histogram.png, DIR/setting_usage.png, DIR/disparity_histogram.png, one
// DIR/images/<row>-<image>.png per row, then DIR/index.html (with a store's confidence, a
// "Confidence" table of each image's curve summary), into a folder claimed for "inspect of
// <store>" (its marker) first. An input image that cannot be found or read is a warning (its
// sheet says so); throws OutputError naming a folder or file it may not or cannot write (nothing
// is written into a foreign folder), StoreError when a hint cannot be read.
WrittenPictures WriteInspectionPictures(const HintStoreReader& store,
                                        const StoreInspection& inspection,
                                        const PictureOptions& options);

}  // namespace depth_hints
