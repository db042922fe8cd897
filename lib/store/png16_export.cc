#include "store/png16_export.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "image/image_io.h"
#include "store/store_attributes.h"

namespace depth_hints {

cv::Mat KittiDisparityImage(const std::string& path, const cv::Mat& disparity) {
  if (disparity.type() != CV_32FC1 || disparity.dims != 2) {
    throw StoreError(path, "cannot write a disparity PNG: disparity must be a 2-D CV_32FC1 image");
  }
  constexpr float kLargest = 65535.f / kPng16DisparityScale;
  cv::Mat image(disparity.size(), CV_16UC1);
  for (int y = 0; y < disparity.rows; ++y) {
    const float* in = disparity.ptr<float>(y);
    uint16_t* out = image.ptr<uint16_t>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if (!(in[x] <= kLargest)) {
        throw StoreError(path, fmt::format("disparity {} px at ({}, {}) does not fit in a KITTI "
                                           "16-bit PNG (at most {:.3f} px); use --format npy",
                                           in[x], x, y, kLargest));
      }
      out[x] = in[x] > 0.f ? static_cast<uint16_t>(std::lround(in[x] * kPng16DisparityScale)) : 0;
    }
  }
  return image;
}

void WriteKittiDisparityPng(const std::string& path, const cv::Mat& disparity,
                            const OutputRule& rule) {
  OutputRule plain = rule;  // no job chunk: the file is what cv::imwrite writes
  plain.job.clear();
  WritePng(path, KittiDisparityImage(path, disparity), plain);
}

std::string Png16Description(const StoreAttributes& attributes, const ImageRecord& record) {
  const HintCamera& camera = attributes.camera;
  nlohmann::ordered_json json;
  json["width"] = camera.width;
  json["height"] = camera.height;
  json["disparity_scale"] = kPng16DisparityScale;
  json["disparity"] = "png / 256 in pixels of width x height; 0 = no hint";
  json["fx"] = camera.fx;
  json["baseline"] = camera.baseline;
  json["depth"] =
      "fx * baseline / (png / 256): the reference's depth, in its normalised units (the "
      "reference camera at width x height, baseline 0.1); calibration gives metres";
  if (record.calibration) {
    const StereoCalibration& calibration = *record.calibration;
    json["calibration"] = {
        {"source_width", record.source_width},
        {"source_height", record.source_height},
        {"fx", calibration.fx},
        {"baseline", calibration.baseline},
        {"doffs", calibration.doffs},
        {"metric_depth",
         "fx * baseline / (png / 256 * source_width / width + doffs), in metres (fx and doffs in "
         "pixels of the source image, baseline in metres)"}};
  } else {
    json["calibration"] = nullptr;
  }
  return json.dump(2) + "\n";
}

}  // namespace depth_hints
