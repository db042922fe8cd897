// A synthetic rectified stereo drive in KITTI raw layout, with exact disparity and a mask of thin
// structures, so that hints can be made and checked without shipping KITTI images.
//
// The scene is a straight street: road with lane markings, pavements, building facades with a
// second row behind, parked cars and vans, lamp posts, sign posts and bollards, and a far backdrop
// (hills and clouds) so that every pixel sees a surface at a finite depth. It is a deterministic
// function of the seed and the length of the drive; textures are procedural noise fixed to the
// surfaces, so both cameras and all frames see the same texture. Shading is Lambertian (no
// view-dependent effects).
//
// World axes are the cameras' (x right, y down, z forward; metres). In frame i the left camera
// (image_02) is at (0, 0, i * metres_per_frame), the right camera (image_03) is `baseline` to its
// right, and the ground is the plane y = kSyntheticCameraHeight. Pixel (u, v) has its centre at
// image coordinates (u, v), as in the projection matrices of KITTI's calibration.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/image_id.h"

namespace depth_hints {

constexpr double kSyntheticCameraHeight = 1.65;  // metres above the ground
constexpr double kSyntheticBaseline = 0.54;      // metres between the cameras

struct SyntheticSequenceOptions {
  int num_frames = 20;  // frames 0 .. num_frames - 1
  int width = 1242;     // pixels; the focal length scales with it
  int height = 375;
  uint32_t seed = 1;  // the street; different seeds give different streets
  std::string date = "2000_01_01";
  int drive = 1;                  // the sequence is "<date>/<date>_drive_<drive, 4 digits>_sync"
  int supersampling = 3;          // image rays per pixel along each axis (box filter), 1 to 8
  double metres_per_frame = 1.0;  // forward motion of the cameras between frames
};

// The rectified pinhole pair, in pixels at the options' width x height: KITTI's focal length of
// 721.5377 px at 1242 px scaled with the width, the principal point at the image centre
// ((width - 1) / 2, (height - 1) / 2); baseline in metres.
struct SyntheticCamera {
  double focal = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double baseline = 0.0;
};
SyntheticCamera SyntheticSequenceCamera(const SyntheticSequenceOptions& options);

// One camera's view of a frame, all width x height.
struct SyntheticView {
  cv::Mat image;  // CV_8UC3 in BGR order (as cv::imread returns it)
  // CV_32FC1, pixels: focal * baseline / depth along the optical axis, of the first surface hit
  // by the pixel-centre ray; finite and > 0 everywhere. In the right view, the surface seen at
  // right pixel (u, v) is seen at left pixel (u + d, v) unless occluded there.
  cv::Mat disparity;
  // CV_8UC1: 255 where the pixel-centre ray first hits a thin structure (a pole, a sign post, a
  // bollard or a lamp arm), else 0.
  cv::Mat thin_mask;
};

struct SyntheticFrame {
  SyntheticView left;
  SyntheticView right;

  const SyntheticView& View(Side side) const { return side == Side::kLeft ? left : right; }
};

// "<date>/<date>_drive_<drive>_sync", the ImageId::sequence of the drive.
std::string SyntheticSequenceName(const SyntheticSequenceOptions& options);

// Renders frame `frame` (0 <= frame < num_frames) of the drive in memory, parallel over rows.
// Throws std::invalid_argument on invalid options or frame.
SyntheticFrame RenderSyntheticFrame(const SyntheticSequenceOptions& options, int frame);

// Folders of the ground truth beside image_02 / image_03 in a sequence folder:
// "disparity_02" / "disparity_03" and "thin_mask_02" / "thin_mask_03".
std::string GroundTruthDisparityFolder(Side side);
std::string ThinMaskFolder(Side side);

// Writes the drive under root (creating folders, overwriting files):
//   <root>/<date>/calib_cam_to_cam.txt                      KITTI's format; P_rect_02 = [f 0 cx 0;
//                                                           0 f cy 0; 0 0 1 0], P_rect_03 the
//                                                           same with -f * baseline at (0, 3)
//   <root>/<sequence>/image_02/data/<frame stem>.png        8-bit RGB, left
//   <root>/<sequence>/image_03/data/<frame stem>.png        8-bit RGB, right
//   <root>/<sequence>/disparity_0{2,3}/<frame stem>.png     16-bit, round(disparity * 256) in
//                                                           1..65535 (KITTI 2015's encoding)
//   <root>/<sequence>/thin_mask_0{2,3}/<frame stem>.png     8-bit, the thin_mask above
// with frame stems from FrameFileStem. Returns the ids of both sides of every frame, frame by
// frame, left first. Each file is written under the output rule, replacing one there (the caller
// owns `root`: the sample command claims it, ClaimOutputFolder), never through a symbolic link.
// Throws std::invalid_argument on invalid options and OutputError when a file cannot be written.
std::vector<ImageId> WriteSyntheticSequence(const std::string& root,
                                            const SyntheticSequenceOptions& options);

}  // namespace depth_hints
