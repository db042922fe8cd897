// The sparsification curves of inspect's image sheets: lib/eval's curves of one image's
// confidence against the ground truth `evaluate --confidence` uses, drawn as lib/report charts.
#pragma once

#include <string>

#include "report/inspection_pictures.h"
#include "store/hint_store_reader.h"

namespace depth_hints {

// For a store with /hints/confidence: the curves of a row against the ground truth under `root`
// (LiDAR for kitti-raw stores, Eigen protocol with the Garg crop; the layout's disparity for
// kitti-2015 and middlebury-2014 stores), or a summary saying there is none or why it could not
// be read. `store` must outlive the result.
ConfidenceCurvesOf GroundTruthConfidenceCurves(const HintStoreReader& store,
                                               const std::string& root);

}  // namespace depth_hints
