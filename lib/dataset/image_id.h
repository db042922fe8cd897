// Names of the images a hint is made for: a KITTI raw sequence, a frame number and a side.
// Plain values and pure functions: safe from any thread.
#pragma once

#include <string>

namespace depth_hints {

// The camera whose view a hint is in: kLeft is KITTI's image_02, kRight is image_03.
enum class Side { kLeft, kRight };

// 'l' or 'r', as in split lists.
char SideLetter(Side side);
// "image_02" for kLeft, "image_03" for kRight.
std::string CameraFolder(Side side);
Side OtherSide(Side side);

struct ImageId {
  std::string sequence;  // "<date>/<date>_drive_XXXX_sync"
  int frame = 0;
  Side side = Side::kLeft;

  bool operator==(const ImageId& other) const {
    return sequence == other.sequence && frame == other.frame && side == other.side;
  }
};

// "2011_09_26/2011_09_26_drive_0001_sync 5 l": the split-list form.
std::string ToString(const ImageId& id);

// A line of a split list or manifest that names no image still gets a store row: its id keeps
// the line's text as the sequence, frame -1 and side kLeft.
ImageId BadLineId(std::string line);
bool IsBadLineId(const ImageId& id);
// The line an id comes from: ToString(id), or a bad line's text.
std::string SplitLineText(const ImageId& id);
// Frame number zero-padded to 10 digits, as in KITTI raw file names.
std::string FrameFileStem(int frame);

}  // namespace depth_hints
