#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>

#include "dataset/csv_manifest.h"
#include "dataset/kitti_layout.h"
#include "dataset/missing_images.h"
#include "dataset/split_list.h"
#include "fusion/cross_check.h"
#include "image/image_header.h"
#include "image/image_io.h"
#include "pipeline/generate_check.h"
#include "pipeline/generate_job.h"
#include "store/hint_store_writer.h"
#include "store/store_attributes.h"
#include "util/output_file.h"

// The inputs of a `generate` job and their check: the options, the rows of its listing, the
// planned store; and `generate --check`.

namespace depth_hints {

namespace fs = std::filesystem;
using generate_internal::Job;
using generate_internal::PairFiles;

namespace {

// The sweep's disparity counts are made for hints 1024 pixels wide: scaled to `width`, rounded
// to SGBM's multiples of 16 (16 at least).
SweepConfig SweepForWidth(SweepConfig sweep, int width) {
  constexpr double kReferenceWidth = 1024.0;
  for (SweepSetting& setting : sweep.settings) {
    const double scaled = setting.num_disparities * width / kReferenceWidth;
    setting.num_disparities = std::max(16, static_cast<int>(std::lround(scaled / 16.0)) * 16);
  }
  return sweep;
}

void CheckSweepFits(const SweepConfig& sweep, int width) {
  for (const SweepSetting& setting : sweep.settings) {
    if (setting.num_disparities >= width) {
      throw std::invalid_argument(
          fmt::format("sweep setting {}x{}: {} disparities do not fit an image {} px wide",
                      setting.block_size, setting.num_disparities, setting.num_disparities, width));
    }
  }
}

// The stereo pairs of the job, as a manifest whatever their source.
StereoManifest ReadInputs(const GenerateOptions& options) {
  if (!options.manifest_path.empty()) return ReadStereoManifest(options.manifest_path);
  if (options.layout && *options.layout != StereoLayout::kKittiRaw) {
    return ScanStereoLayout(*options.layout, options.layout_root);
  }
  return KittiRawManifest(options.kitti_root, ReadSplitList(options.split_path),
                          options.image_extension);
}

// The store rows of a manifest's lines, and their pairs' files: one row per side a line
// makes; one failed row, named by its text, for a bad line that names no pair. Each line is
// freed once its rows are made (a split list of a million bad lines is not held twice).
void AddRows(std::vector<ManifestLine> lines, SideChoice sides, std::vector<ImageRecord>* rows,
             std::vector<PairFiles>* files) {
  rows->reserve(rows->size() + lines.size());
  files->reserve(files->size() + lines.size());
  for (ManifestLine& line : lines) {
    if (!line.pair) {
      ImageRecord record;
      record.id = BadLineId(line.text);
      record.status = ImageStatus::kFailed;
      record.error = std::move(line.error);
      line = ManifestLine();
      rows->push_back(std::move(record));
      files->emplace_back();
      continue;
    }
    const ManifestPair& pair = *line.pair;
    std::vector<Side> row_sides;
    if (pair.only_side) {
      row_sides = {*pair.only_side};
    } else if (sides == SideChoice::kBoth) {
      row_sides = {Side::kLeft, Side::kRight};
    } else {
      row_sides = {sides == SideChoice::kLeft ? Side::kLeft : Side::kRight};
    }
    for (const Side side : row_sides) {
      ImageRecord record;
      record.id = ImageId{pair.sequence, pair.frame, side};
      record.calibration = pair.calibration;
      if (!line.good()) {
        record.status = ImageStatus::kFailed;
        record.error = line.error;
      }
      rows->push_back(std::move(record));
      files->push_back(line.good() ? PairFiles{pair.left_path, pair.right_path} : PairFiles{});
    }
    line = ManifestLine();
  }
}

// The size of the images of the first good pair (the size of a --native store); nullopt when
// there is none or it cannot be read (its row fails with the reason).
std::optional<cv::Size> FirstPairSize(const std::vector<PairFiles>& files) {
  for (const PairFiles& pair : files) {
    if (pair.left.empty()) continue;
    try {
      return ReadRgbImage(pair.left).size();
    } catch (const ImageError&) {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

// Moves the text of every line whose images are not there from `lines` to `skipped`, unless no
// usable line would be left (then none is: the run is refused as a wrong root or list, with its
// hint).
void LeaveOutMissing(std::vector<ManifestLine>* lines, std::vector<std::string>* skipped) {
  const auto missing = std::stable_partition(
      lines->begin(), lines->end(), [](const ManifestLine& line) { return !ImagesMissing(line); });
  if (std::none_of(lines->begin(), missing, [](const ManifestLine& line) { return line.good(); })) {
    return;
  }
  for (auto line = missing; line != lines->end(); ++line) skipped->push_back(line->text);
  lines->erase(missing, lines->end());
}

}  // namespace

namespace generate_internal {

// Checks what can be checked before anything is read; the sweep against the hint width is
// checked by PlanJob once that width is known.
void ValidateOptions(const GenerateOptions& options) {
  const int sources =
      !options.kitti_root.empty() + !options.manifest_path.empty() + options.layout.has_value();
  if (sources != 1) {
    throw std::invalid_argument(
        "give exactly one source of images: a KITTI root with a split list, a manifest, or a "
        "layout with its root");
  }
  if (!options.kitti_root.empty() && options.split_path.empty()) {
    throw std::invalid_argument("a KITTI raw root needs a split list");
  }
  if (options.layout == StereoLayout::kKittiRaw) {
    throw std::invalid_argument("the kitti-raw layout is a KITTI root with a split list");
  }
  if (!options.native_size && (options.hint_size.width < 16 || options.hint_size.height < 16)) {
    throw std::invalid_argument(fmt::format("hint size {}x{} is too small (16x16 at least)",
                                            options.hint_size.width, options.hint_size.height));
  }
  if (options.sweep.settings.empty() || options.sweep.settings.size() >= kHoleSetting) {
    throw std::invalid_argument("the sweep needs 1 to 254 settings");
  }
  if (options.deflate_level < 0 || options.deflate_level > 9) {
    throw std::invalid_argument("deflate level must be 0..9");
  }
  if (const std::string unavailable = StoreCodecUnavailable(options.codec); !unavailable.empty()) {
    throw std::invalid_argument(unavailable);
  }
  std::error_code error;
  if (!options.kitti_root.empty() && !fs::is_directory(options.kitti_root, error)) {
    throw std::runtime_error(
        fmt::format("KITTI root {} is not a readable folder", options.kitti_root));
  }
  if (options.out_path.empty()) throw std::invalid_argument("no output store given");
  if (!(options.cross_check_pixels >= 0 && options.cross_check_pixels <= 1000)) {
    throw std::invalid_argument(fmt::format(
        "--cross-check {} is no tolerance in pixels (0 to 1000)", options.cross_check_pixels));
  }
  if (options.fusion.holes.rule == HoleRule::kCrossCheck && options.cross_check_pixels == 0) {
    throw std::invalid_argument("--holes cross-check needs the cross-check's tolerance");
  }
  if (options.cross_check_pixels > 0 && !options.extra_candidates.empty()) {
    throw std::invalid_argument(
        "--cross-check and --extra-candidates cannot be combined yet: give one of them");
  }
  if (options.restart && options.retry_failed) {
    throw std::invalid_argument(
        "--restart makes every row again, --retry-failed only the failed "
        "ones: give one of them");
  }
  if (fs::is_directory(options.out_path, error)) {
    throw std::runtime_error(
        fmt::format("output {} is a folder; give the path of the store file", options.out_path));
  }
  if (options.skip_missing && options.shard) {
    throw std::invalid_argument(
        "--skip-missing decides in each run which frames are there, so shards could disagree on "
        "their rows: write the present lines once (depth-hints split --kitti-root ROOT "
        "--intersect SPLIT --out PRESENT) and give every shard that list");
  }
}

// Throws std::runtime_error when a file generate writes (the store, its .partial, .journal,
// summary and skipped list) is one of its inputs (split list, manifest, an image of any row): it
// would be replaced or removed before it is read. Compares files, not names (links, ../ and all).
void CheckOutputIsNoInput(const std::string& store_path, const GenerateOptions& options,
                          const std::vector<PairFiles>& files) {
  FileSet outputs;
  for (const std::string& output : {store_path, store_path + ".partial", store_path + ".journal",
                                    SummaryPath(store_path), SkippedListPath(store_path)}) {
    outputs.Add(output, output);
  }
  if (outputs.empty()) return;  // nothing written there yet: no input can be there
  const auto check = [&](const std::string& input, const char* what) {
    if (const std::string* output = outputs.Find(input)) {
      throw std::runtime_error(fmt::format(
          "{} (written by this generate for --out {}) is the {} {}: give --out a new file; "
          "nothing was changed",
          *output, options.out_path, what, input));
    }
  };
  check(options.split_path, "split list");
  check(options.manifest_path, "manifest");
  for (const PairFiles& pair : files) {
    check(pair.left, "left image");
    check(pair.right, "right image");
  }
}

// Per row, whether its pair's other side is a row too (the left and the right of one frame).
std::vector<bool> OtherSideListed(const std::vector<ImageRecord>& rows,
                                  const std::vector<PairFiles>& files) {
  std::map<std::pair<std::string, std::string>, std::array<bool, 2>> sides_of_pair;
  const auto side_index = [](Side side) { return side == Side::kLeft ? 0 : 1; };
  for (size_t row = 0; row < rows.size(); ++row) {
    if (files[row].left.empty()) continue;
    sides_of_pair[{files[row].left, files[row].right}][side_index(rows[row].id.side)] = true;
  }
  std::vector<bool> listed(rows.size(), false);
  for (size_t row = 0; row < rows.size(); ++row) {
    if (files[row].left.empty()) continue;
    listed[row] = sides_of_pair[{files[row].left, files[row].right}]
                               [side_index(OtherSide(rows[row].id.side))];
  }
  return listed;
}

Job PlanJob(const GenerateOptions& options) {
  StereoManifest manifest = ReadInputs(options);
  const std::string& listing = !options.manifest_path.empty() ? options.manifest_path
                               : options.layout               ? options.layout_root
                                                              : options.split_path;
  if (manifest.lines.empty()) {
    throw std::runtime_error(fmt::format("{} lists no images", listing));
  }
  Job job;
  if (options.skip_missing) LeaveOutMissing(&manifest.lines, &job.skipped_lines);
  AddRows(std::move(manifest.lines), options.sides, &job.rows, &job.files);
  cv::Size hint_size = options.hint_size;
  if (options.native_size) hint_size = FirstPairSize(job.files).value_or(options.hint_size);
  StoreAttributes& attributes = job.attributes;
  attributes.camera = HintCamera::Reference(hint_size.width, hint_size.height);
  attributes.sweep =
      options.scale_sweep ? SweepForWidth(options.sweep, hint_size.width) : options.sweep;
  CheckSweepFits(attributes.sweep, hint_size.width);
  attributes.tool_version = options.tool_version;
  attributes.holes = RecordedHolePolicy(options.fusion.holes);
  if (options.fusion.keep_confidence) {
    attributes.confidence_scale = ConfidenceScale(options.fusion.confidence_signal);
    if (options.cross_check_pixels > 0) {
      attributes.confidence_scale = CrossCheckScale(attributes.confidence_scale);
    }
  }
  attributes.cross_check_pixels = options.cross_check_pixels;
  attributes.inverse_intrinsics = attributes.camera.WarpInverseIntrinsicsName();
  attributes.matcher = NameOf(options.matcher);
  attributes.codec = options.codec;
  if (!options.extra_candidates.empty()) {
    attributes.extra_candidates =
        fs::absolute(options.extra_candidates).lexically_normal().string();
    attributes.extra_candidates_only = options.no_sweep;
  }
  if (options.layout) {
    attributes.source_root = fs::absolute(options.layout_root).string();
    attributes.split_path = LayoutListing(*options.layout, attributes.source_root);
  } else {
    attributes.source_root = options.manifest_path.empty()
                                 ? fs::absolute(options.kitti_root).string()
                                 : fs::absolute(options.manifest_path).parent_path().string();
    attributes.split_path = fs::absolute(listing).string();
  }
  attributes.split_sha256 = manifest.sha256;
  for (size_t row = 0; row < job.rows.size(); ++row) {
    const PairFiles& pair = job.files[row];
    const std::string& base = job.rows[row].id.side == Side::kLeft ? pair.left : pair.right;
    if (!base.empty()) {
      job.rows[row].image_path =
          fs::path(base).lexically_relative(attributes.source_root).generic_string();
    }
  }
  job.other_side_listed = OtherSideListed(job.rows, job.files);
  job.store_path = options.out_path;
  if (options.shard) job.store_path = ShardStorePath(options.out_path, *options.shard);
  CheckOutputIsNoInput(job.store_path, options, job.files);
  if (options.shard) {
    const auto [first, end] = ShardRows(job.rows.size(), *options.shard);
    if (first == end) {
      throw std::invalid_argument(fmt::format("shard {}/{} of {} is empty: it lists only {} images",
                                              options.shard->index, options.shard->count, listing,
                                              job.rows.size()));
    }
    job.placement =
        ShardPlacement{options.shard->index, options.shard->count, first, job.rows.size()};
    job.rows = std::vector<ImageRecord>(job.rows.begin() + first, job.rows.begin() + end);
    job.files = std::vector<PairFiles>(job.files.begin() + first, job.files.begin() + end);
    job.other_side_listed = std::vector<bool>(job.other_side_listed.begin() + first,
                                              job.other_side_listed.begin() + end);
  }
  job.partial_path = job.store_path + ".partial";
  job.journal_path = job.store_path + ".journal";
  return job;
}

void CountCrossChecked(const Job& job, GenerateSummary* summary) {
  if (job.attributes.cross_check_pixels <= 0) return;
  for (size_t row = 0; row < job.rows.size(); ++row) {
    if (job.files[row].left.empty()) continue;
    if (job.other_side_listed[row]) {
      ++summary->images_cross_checked;
      continue;
    }
    ++summary->images_one_sided;
    if (summary->one_sided.size() < kListedFailures) {
      summary->one_sided.push_back(SplitLineText(job.rows[row].id));
    }
  }
}

// A folder one level above or below `root` under which some of the first rows' images are.
std::optional<std::string> NearbyKittiRoot(const std::string& root,
                                           const std::vector<ImageRecord>& rows,
                                           ImageExtension extension) {
  std::vector<fs::path> candidates = {fs::absolute(root).lexically_normal().parent_path()};
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(root, error)) {
    if (entry.is_directory(error)) candidates.push_back(entry.path());
  }
  constexpr size_t kTried = 8;
  for (const fs::path& candidate : candidates) {
    for (size_t row = 0; row < std::min(rows.size(), kTried); ++row) {
      const ImageId& id = rows[row].id;
      if (IsBadLineId(id)) continue;
      if (FindKittiImageFile(candidate.string(), id.sequence, id.frame, id.side, extension).path) {
        return candidate.string();
      }
    }
  }
  return std::nullopt;
}

}  // namespace generate_internal

InputCheck CheckInputs(const GenerateOptions& options) {
  generate_internal::ValidateOptions(options);
  const Job job = generate_internal::PlanJob(options);
  InputCheck check;
  check.skipped = job.skipped_lines.size();
  check.hint_size = {job.attributes.camera.width, job.attributes.camera.height};
  check.distinct_runs = PlanSweep(job.attributes.sweep).setting_of_run.size();
  std::map<std::string, size_t> group_of_name;
  for (size_t row = 0; row < job.rows.size(); ++row) {
    const ImageRecord& record = job.rows[row];
    std::string name = record.id.sequence;
    if (options.kitti_root.empty()) {
      const size_t slash = name.rfind('/');
      name = slash == std::string::npos ? "(no folder)" : name.substr(0, slash);
    }
    const auto [known, is_new] = group_of_name.try_emplace(name, check.groups.size());
    if (is_new) check.groups.push_back({name});
    InputCheck::Group& group = check.groups[known->second];
    std::string problem = record.error;
    if (problem.empty()) {
      try {
        const cv::Size left = ReadImageSize(job.files[row].left);
        const cv::Size right = ReadImageSize(job.files[row].right);
        if (left != right) {
          problem = fmt::format("left and right images differ in size ({}x{} vs {}x{}): {} / {}",
                                left.width, left.height, right.width, right.height,
                                job.files[row].left, job.files[row].right);
        } else if (!check.source_size) {
          check.source_size = left;
        }
      } catch (const ImageError& error) {
        problem = error.what();
      }
    }
    if (problem.empty()) {
      ++group.present;
      ++check.present;
    } else {
      ++group.missing;
      ++check.missing;
      check.problems.push_back({SplitLineText(record.id), problem});
    }
  }
  if (check.present == 0 && !options.kitti_root.empty()) {
    check.suggested_root =
        generate_internal::NearbyKittiRoot(options.kitti_root, job.rows, options.image_extension);
  }
  return check;
}

std::string SuggestedRootText(const std::optional<std::string>& root) {
  return root ? fmt::format("; the split's images are under {}: did you mean --kitti-root {}?",
                            *root, *root)
              : "";
}

}  // namespace depth_hints
