// evaluate's scores of a store against its ground truth as report tables, for inspect's page:
// lib/eval's evaluation laid out as lib/report tables.
#pragma once

#include <string>
#include <vector>

#include "report/report_table.h"
#include "store/hint_store_reader.h"

namespace depth_hints {

// The tables `depth-hints evaluate STORE --root ROOT` prints, for the store's layout: LiDAR
// (Eigen protocol) per sequence and overall for kitti-raw stores; the ground-truth disparity per
// image and overall for kitti-2015 and middlebury-2014 stores. One table saying why when no
// image could be scored. Reads every done row (as evaluate does).
std::vector<ReportTable> EvaluationTables(const HintStoreReader& store, const std::string& root);

}  // namespace depth_hints
