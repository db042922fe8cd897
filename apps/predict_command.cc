#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "dataset/kitti_layout.h"
#include "dataset/split_list.h"
#include "image/image_io.h"
#include "report/hint_picture.h"
#include "store/npy_export.h"
#include "train/depth_predictor.h"
#include "train/trainer.h"
#include "util/output_file.h"

namespace depth_hints::cli {
namespace {

struct PredictArgs {
  std::string checkpoint;
  std::vector<std::string> images;
  std::string kitti_root, split_path, out_dir;
  bool post_process = false;
  bool overwrite = false;
  double scale = kStereoScaleFactor;
  int threads = 0;  // torch intra-op threads; 0: all cores
};

struct Job {
  std::string input;
  std::string out_stem;  // without extension
};

// Writes <stem>.npy (depth, float32 (1,H,W)) and <stem>.png (the input above its colour-mapped
// inverse depth, with a colour bar in 1/m).
// `rule`: the --out folder is this run's (its marker), the inputs never written over.
void PredictOne(const DepthPredictor& predictor, const PredictArgs& args, const Job& job,
                const OutputRule& rule) {
  const cv::Mat rgb = ReadRgbImage(job.input);
  const cv::Mat disparity = predictor.PredictDisparity(rgb, rgb.size(), args.post_process);
  cv::Mat depth;
  cv::divide(args.scale, disparity, depth);
  std::filesystem::create_directories(std::filesystem::path(job.out_stem).parent_path());
  WriteNpyDepth(job.out_stem + ".npy", depth, rule);
  const cv::Mat inverse_depth = disparity / args.scale;
  const HintPictureStyle style{AutomaticScale(inverse_depth, MapUnits::kInverseDepth),
                               fmt::format("1/m (depth = {} / disparity)", args.scale)};
  const cv::Mat picture =
      HintPicture(fmt::format("{} (predicted by {})", job.input, args.checkpoint), rgb,
                  {{"predicted inverse depth", inverse_depth}}, style);
  WritePng(job.out_stem + ".png", picture, rule);
}

int Run(const PredictArgs& args) {
  if (args.images.empty() == args.split_path.empty()) {
    throw CLI::ValidationError("predict needs either --input or --split (with --kitti-root)");
  }
  std::vector<Job> jobs;
  const std::filesystem::path out(args.out_dir);
  std::map<std::string, std::string> input_of_stem;
  for (const std::string& image : args.images) {
    const std::string stem = (out / std::filesystem::path(image).stem()).string();
    const auto [earlier, is_new] = input_of_stem.emplace(stem, image);
    if (!is_new) {
      throw CLI::ValidationError(
          "--input", fmt::format("{} and {} would both be written as {}.npy/.png: predict them "
                                 "into different --out folders, or rename one",
                                 earlier->second, image, stem));
    }
    jobs.push_back({image, stem});
  }
  if (!args.split_path.empty()) {
    if (args.kitti_root.empty()) throw CLI::ValidationError("--split needs --kitti-root");
    for (const SplitLine& line : ReadSplitList(args.split_path).lines) {
      if (!line.id) {
        throw std::runtime_error(
            fmt::format("{}: line {}: {}", args.split_path, line.line_number, line.error));
      }
      const ImageId& id = *line.id;
      const auto path = FindKittiImage(args.kitti_root, id.sequence, id.frame, id.side);
      if (!path) {
        throw std::runtime_error(
            fmt::format("{}: line {}: no image {}.png/.jpg", args.split_path, line.line_number,
                        KittiImageStem(args.kitti_root, id.sequence, id.frame, id.side)));
      }
      jobs.push_back(
          {*path, (out / id.sequence / CameraFolder(id.side) / FrameFileStem(id.frame)).string()});
    }
  }
  SetTorchThreads(args.threads);
  const DepthPredictor predictor(args.checkpoint);
  FileSet inputs;
  inputs.Add(args.checkpoint, "the checkpoint");
  for (const Job& job : jobs) inputs.Add(job.input, "the input image");
  OutputRule rule;
  rule.job = JobIdentity("predict", args.checkpoint);
  rule.overwrite = true;
  rule.inputs = &inputs;
  ClaimOutputFolder(args.out_dir, rule.job, args.overwrite);
  int failed = 0;
  for (const Job& job : jobs) {
    try {
      PredictOne(predictor, args, job, rule);
    } catch (const std::exception& error) {
      fmt::print(stderr, "predict: {}\n", error.what());
      ++failed;
    }
  }
  fmt::print("predict: {} of {} images written under {} (.npy depth x{}, .png disparity)\n",
             jobs.size() - failed, jobs.size(), args.out_dir, args.scale);
  if (failed == 0) return kExitOk;
  return failed == static_cast<int>(jobs.size()) ? kExitError : kExitSomeFailed;
}

}  // namespace

void AddPredictCommand(CLI::App& app, int* status) {
  auto args = std::make_shared<PredictArgs>();
  CLI::App* command = app.add_subcommand(
      "predict", "Depth of images from a trained checkpoint, as .npy and a colour-mapped .png");
  command->add_option("--checkpoint", args->checkpoint, "checkpoint written by train")->required();
  // --image names a row of a store in picture and inspect; here the inputs are image files.
  command->add_option("--input", args->images, "image file(s) to predict");
  command->add_option("--image", args->images)->group("");  // its name before 0.3
  command->add_option("--kitti-root", args->kitti_root, "KITTI raw root, with --split");
  command->add_option("--split", args->split_path, "split list of images to predict");
  command->add_option("--out", args->out_dir, "output folder")->required();
  command->add_flag("--post-process", args->post_process,
                    "average with the prediction of the flipped image (monodepth)");
  command
      ->add_option("--scale", args->scale,
                   "depth written = scale / disparity (5.4: KITTI metres; 1: training units)")
      ->capture_default_str();
  AddOverwriteOption(command, &args->overwrite);
  command->add_option("--threads", args->threads, "torch threads (0: all cores)")
      ->check(CountOrZero("all cores"))
      ->capture_default_str();
  command->callback([args, status] { *status = Run(*args); });
}

}  // namespace depth_hints::cli
