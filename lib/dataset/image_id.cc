#include "dataset/image_id.h"

#include <fmt/format.h>

#include <utility>

namespace depth_hints {

char SideLetter(Side side) { return side == Side::kLeft ? 'l' : 'r'; }

std::string CameraFolder(Side side) { return side == Side::kLeft ? "image_02" : "image_03"; }

Side OtherSide(Side side) { return side == Side::kLeft ? Side::kRight : Side::kLeft; }

std::string ToString(const ImageId& id) {
  return fmt::format("{} {} {}", id.sequence, id.frame, SideLetter(id.side));
}

ImageId BadLineId(std::string line) { return ImageId{std::move(line), -1, Side::kLeft}; }

bool IsBadLineId(const ImageId& id) { return id.frame < 0; }

std::string SplitLineText(const ImageId& id) {
  return IsBadLineId(id) ? id.sequence : ToString(id);
}

std::string FrameFileStem(int frame) { return fmt::format("{:010d}", frame); }

}  // namespace depth_hints
