// The size of a PNG or JPEG image from its header alone, without decoding it: what
// `generate --check` reads of every image.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace depth_hints {

// Width and height from the PNG IHDR chunk or the JPEG start-of-frame marker (reading at most
// the first 1 MiB). Throws ImageError (image_io.h) naming the file when it cannot be opened, is
// neither PNG nor JPEG, or its header is cut short.
cv::Size ReadImageSize(const std::string& path);

}  // namespace depth_hints
