// The inspect report as pictures and one page: charts of coverage, setting usage and disparity,
// a sheet per picked image (see HintSheet), and index.html showing them all with the tables and
// a contents list (the PNGs referenced relatively beside it, no script or style from elsewhere).
#pragma once

#include <string>
#include <vector>

#include "report/store_inspection.h"
#include "store/hint_store_reader.h"

namespace depth_hints {

struct PictureOptions {
  std::string dir;           // created if missing
  std::string kitti_root;    // where the input images are; empty: the store's source_root
  std::vector<size_t> rows;  // the images to draw (see PictureRows)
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
// DIR/images/<row>-<image>.png per row, then DIR/index.html. An input image that cannot be found
// or read is a warning (its sheet says so); throws std::runtime_error naming a file it cannot
// write, StoreError when a hint cannot be read.
WrittenPictures WriteInspectionPictures(const HintStoreReader& store,
                                        const StoreInspection& inspection,
                                        const PictureOptions& options);

}  // namespace depth_hints
