#include "dataset/stereo_manifest.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "dataset/csv_manifest.h"
#include "dataset/kitti_2015_layout.h"
#include "dataset/kitti_layout.h"
#include "dataset/middlebury_2014_layout.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

void WriteFile(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The manifest's bad lines' errors, and the names of its good pairs.
std::vector<std::string> Errors(const StereoManifest& manifest) {
  std::vector<std::string> errors;
  for (const ManifestLine& line : manifest.lines) {
    if (!line.good()) errors.push_back(line.error);
  }
  return errors;
}

std::vector<std::string> PairNames(const StereoManifest& manifest) {
  std::vector<std::string> names;
  for (const ManifestLine& line : manifest.lines) {
    if (line.good()) names.push_back(line.pair->sequence);
  }
  return names;
}

// How the manifests spell a path: absolute and lexically normal.
std::string Normal(const fs::path& path) { return fs::absolute(path).lexically_normal().string(); }

std::string ThrownMessage(const std::function<void()>& run) {
  try {
    run();
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "(nothing thrown)";
}

TEST(StereoManifest, ReadsQuotedFieldsRelativePathsAndCalibration) {
  const fs::path dir = testing::MakeScratchDir("manifest_good");
  for (const char* image : {"a/left.png", "a/right.png", "b, c/im \"0\".png", "b, c/im1.png"}) {
    WriteFile(dir / "images" / image, "x");
  }
  const fs::path absolute_right = dir / "images" / "a" / "right.png";
  // BOM, CRLF, blank lines, blanks around fields, columns in another order, an absolute path.
  WriteFile(dir / "lists" / "pairs.csv",
            "\xEF\xBB\xBF"
            "left,id, right ,fx,baseline,doffs\r\n"
            "\r\n"
            "../images/a/left.png, first ," +
                absolute_right.string() +
                ",721.5,0.54,\r\n"
                "\"../images/b, c/im \"\"0\"\".png\",\"second, quoted\",\"../images/b, c/im1.png\","
                "999.421,0.193001,32.778\n"
                "  \n"
                "../images/a/right.png,third,../images/a/left.png,,,\n");
  const StereoManifest manifest = ReadStereoManifest((dir / "lists" / "pairs.csv").string());
  EXPECT_TRUE(Errors(manifest).empty()) << Errors(manifest)[0];
  ASSERT_EQ(manifest.lines.size(), 3u);
  EXPECT_EQ(manifest.sha256.size(), 64u);

  const ManifestLine& first = manifest.lines[0];
  EXPECT_EQ(first.line_number, 3);
  EXPECT_EQ(first.pair->sequence, "first");
  EXPECT_EQ(first.pair->frame, 0);
  EXPECT_FALSE(first.pair->only_side);
  EXPECT_EQ(first.pair->left_path, (dir / "images" / "a" / "left.png").string());
  EXPECT_EQ(first.pair->right_path, absolute_right.string());
  ASSERT_TRUE(first.pair->calibration);
  EXPECT_DOUBLE_EQ(first.pair->calibration->fx, 721.5);
  EXPECT_DOUBLE_EQ(first.pair->calibration->baseline, 0.54);
  EXPECT_DOUBLE_EQ(first.pair->calibration->doffs, 0.0);

  const ManifestPair& second = *manifest.lines[1].pair;
  EXPECT_EQ(second.sequence, "second, quoted");
  EXPECT_EQ(second.left_path, (dir / "images" / "b, c" / "im \"0\".png").string());
  EXPECT_DOUBLE_EQ(second.calibration->doffs, 32.778);

  EXPECT_EQ(manifest.lines[2].line_number, 6);
  EXPECT_FALSE(manifest.lines[2].pair->calibration);
}

TEST(StereoManifest, NamesEveryBadLineOnceAndKeepsTheGoodOnes) {
  const fs::path dir = testing::MakeScratchDir("manifest_bad");
  WriteFile(dir / "l.png", "x");
  WriteFile(dir / "r.png", "x");
  fs::create_directories(dir / "folder.png");
  const std::string path = (dir / "pairs.csv").string();
  const std::vector<std::pair<std::string, std::string>> bad_lines = {
      {"short,l.png", "missing column 'right'"},
      {"long,l.png,r.png,1,2,x", "6 fields, but the header has 5 columns"},
      {"missing,l.png,nope.png,,", "missing right image " + (dir / "nope.png").string()},
      {"folder,folder.png,r.png,,",
       "left image " + (dir / "folder.png").string() + " is not a file"},
      {"negative,l.png,r.png,-721,0.5", "fx '-721' is not a positive number"},
      {"zero,l.png,r.png,721,0", "baseline '0' is not a positive number"},
      {"text,l.png,r.png,721,half", "baseline 'half' is not a positive number"},
      {"lonely,l.png,r.png,721,", "fx is given without baseline"},
      {",l.png,r.png,,", "empty 'id'"},
      {"noleft,,r.png,,", "empty 'left'"},
      {"good,r.png,l.png,,", "id 'good' is already used on line 2"},
      {"same,l.png,l.png,,", "left and right are the same file"},
      {"\"open,l.png,r.png,,", "the quote opened at column 1 is not closed"},
      {"\"closed\"x,l.png,r.png,,", "text after the closing quote at column 9"},
  };
  std::string csv = "id,left,right,fx,baseline\ngood,l.png,r.png,721,0.54\n";
  for (const auto& [line, problem] : bad_lines) csv += line + "\n";
  csv += "also_good,l.png,r.png,,\n";
  WriteFile(path, csv);

  const StereoManifest manifest = ReadStereoManifest(path);
  EXPECT_EQ(PairNames(manifest), (std::vector<std::string>{"good", "also_good"}));
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), bad_lines.size());
  for (size_t i = 0; i < errors.size(); ++i) {
    const std::string where = path + ":" + std::to_string(i + 3) + ": ";
    EXPECT_EQ(errors[i].rfind(where, 0), 0u) << errors[i];
    EXPECT_NE(errors[i].find(bad_lines[i].second), std::string::npos)
        << "expected '" << bad_lines[i].second << "' in: " << errors[i];
  }
  // A bad line keeps its text, and the name of its pair once its id is known and new.
  const ManifestLine& negative = manifest.lines[5];
  EXPECT_EQ(negative.text, "negative,l.png,r.png,-721,0.5");
  ASSERT_TRUE(negative.pair);
  EXPECT_EQ(negative.pair->sequence, "negative");
  EXPECT_FALSE(manifest.lines[1].pair) << "a line without a right column names no pair";
  EXPECT_FALSE(manifest.lines[11].pair) << "a repeated id names no pair of its own";
}

TEST(StereoManifest, BadHeaderOrFileIsOneErrorNamingTheFile) {
  const fs::path dir = testing::MakeScratchDir("manifest_header");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"id,left\n", "the header has no 'right' column"},
      {"id,left,right,focal\n", "unknown column 'focal'"},
      {"id,left,right,left\n", "column 'left' appears twice"},
      {"\n\n", "no header row"},
  };
  for (const auto& [bytes, problem] : cases) {
    const std::string path = (dir / "manifest.csv").string();
    WriteFile(path, bytes);
    const std::string message = ThrownMessage([&] { ReadStereoManifest(path); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
  }
  const std::string missing = (dir / "absent.csv").string();
  EXPECT_NE(ThrownMessage([&] { ReadStereoManifest(missing); }).find(missing), std::string::npos);
}

TEST(StereoManifest, LayoutNames) {
  EXPECT_EQ(FindStereoLayout("kitti-raw"), StereoLayout::kKittiRaw);
  EXPECT_EQ(FindStereoLayout("kitti-2015"), StereoLayout::kKitti2015);
  EXPECT_EQ(FindStereoLayout("middlebury-2014"), StereoLayout::kMiddlebury2014);
  EXPECT_FALSE(FindStereoLayout("middlebury"));
  for (const StereoLayoutInfo& info : StereoLayouts()) {
    EXPECT_EQ(FindStereoLayout(StereoLayoutName(info.layout)), info.layout);
  }
  EXPECT_EQ(StereoLayouts().size(), 3u);
}

// A store records its layout in its listing text; evaluate reads it back from there.
TEST(StereoManifest, LayoutListingNamesItsLayout) {
  for (const StereoLayoutInfo& info : StereoLayouts()) {
    EXPECT_EQ(LayoutOfListing(LayoutListing(info.layout, "/data/a layout of b")), info.layout);
  }
  EXPECT_FALSE(LayoutOfListing("/data/splits/eigen_full/train_files.txt"));
  EXPECT_FALSE(LayoutOfListing("kitti-2016 layout of /data"));
}

TEST(StereoManifest, KittiRawFromASplitList) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = testing::SharedDir() / "data" / "kitti_raw";
  const fs::path dir = testing::MakeScratchDir("manifest_kitti_raw");
  const std::string split_path = (dir / "split.txt").string();
  WriteFile(split_path,
            "2011_09_26/2011_09_26_drive_0001_sync 0 r\n"
            "not a split line at all\n"
            "2011_09_26/2011_09_26_drive_0001_sync 999999 l\n"
            "2011_09_26/2011_09_26_drive_0001_sync 0000000000 l\n");
  const StereoManifest manifest = KittiRawManifest(root.string(), ReadSplitList(split_path));
  ASSERT_EQ(manifest.lines.size(), 4u);
  EXPECT_EQ(manifest.sha256, ReadSplitList(split_path).sha256);

  const ManifestPair& right = *manifest.lines[0].pair;
  EXPECT_EQ(right.sequence, "2011_09_26/2011_09_26_drive_0001_sync");
  EXPECT_EQ(right.frame, 0);
  EXPECT_EQ(right.only_side, Side::kRight);
  const fs::path drive = root / "2011_09_26" / "2011_09_26_drive_0001_sync";
  EXPECT_EQ(right.left_path, Normal(drive / "image_02/data/0000000000.png"));
  EXPECT_EQ(right.right_path, Normal(drive / "image_03/data/0000000000.png"));
  EXPECT_EQ(manifest.lines[3].pair->only_side, Side::kLeft);
  // 2011_09_26's colour pair: P_rect_02[0,0], (P_rect_02[0,3] - P_rect_03[0,3]) / fx.
  ASSERT_TRUE(right.calibration);
  EXPECT_DOUBLE_EQ(right.calibration->fx, 721.5377);
  EXPECT_NEAR(right.calibration->baseline, (44.85728 + 339.5242) / 721.5377, 1e-12);
  EXPECT_DOUBLE_EQ(right.calibration->doffs, 0.0);

  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].rfind(split_path + ": malformed split line 2", 0), 0u) << errors[0];
  EXPECT_EQ(errors[1].rfind(split_path + ":3: ", 0), 0u) << errors[1];
  EXPECT_NE(errors[1].find("missing image "), std::string::npos) << errors[1];
  EXPECT_NE(errors[1].find("image_02/data/0000999999.png (nor .jpg)"), std::string::npos)
      << errors[1];
  ASSERT_TRUE(manifest.lines[2].pair) << "the split line names its image";
  EXPECT_EQ(manifest.lines[2].pair->frame, 999999);
  EXPECT_EQ(manifest.lines[2].pair->only_side, Side::kLeft);
  EXPECT_FALSE(manifest.lines[1].pair);
  EXPECT_EQ(manifest.lines[1].text, "not a split line at all");
}

TEST(StereoManifest, KittiRawFindsEveryImageOfTheSharedTree) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const std::string root = (testing::SharedDir() / "data" / "kitti_raw").string();
  const std::string split = (testing::MakeScratchDir("manifest_kitti_all") / "all.txt").string();
  WriteSplitList(split, ScanKittiRaw(root));
  const StereoManifest manifest = KittiRawManifest(root, ReadSplitList(split));
  EXPECT_EQ(manifest.lines.size(), 32u);
  EXPECT_TRUE(Errors(manifest).empty()) << Errors(manifest)[0];
}

// A one-frame KITTI raw tree of copies of the shared frame 0 of drive 0001, with the listed
// calibration files of the shared day.
fs::path OneFrameKittiRaw(const std::string& name, std::vector<std::string> calibration_files) {
  const fs::path shared = testing::SharedDir() / "data" / "kitti_raw" / "2011_09_26";
  const fs::path root = testing::MakeScratchDir(name);
  for (const char* camera : {"image_02", "image_03"}) {
    const fs::path image = fs::path("2011_09_26_drive_0001_sync") / camera / "data/0000000000.png";
    fs::create_directories((root / "2011_09_26" / image).parent_path());
    fs::copy_file(shared / image, root / "2011_09_26" / image);
  }
  for (const std::string& file : calibration_files) {
    fs::copy_file(shared / file, root / "2011_09_26" / file);
  }
  return root;
}

TEST(StereoManifest, KittiRawCalibrationAbsentOrBroken) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const std::string line = "2011_09_26/2011_09_26_drive_0001_sync 0 l\n";
  const fs::path cam_only = OneFrameKittiRaw("manifest_raw_cam_only", {"calib_cam_to_cam.txt"});
  WriteFile(cam_only / "split.txt", line);
  const StereoManifest uncalibrated =
      KittiRawManifest(cam_only.string(), ReadSplitList((cam_only / "split.txt").string()));
  ASSERT_TRUE(Errors(uncalibrated).empty()) << Errors(uncalibrated)[0];
  EXPECT_FALSE(uncalibrated.lines[0].pair->calibration);

  const fs::path broken = OneFrameKittiRaw("manifest_raw_broken", {"calib_velo_to_cam.txt"});
  WriteFile(broken / "2011_09_26" / "calib_cam_to_cam.txt", "P_rect_02: 1 2 3\n");
  WriteFile(broken / "split.txt", line + line);
  const StereoManifest manifest =
      KittiRawManifest(broken.string(), ReadSplitList((broken / "split.txt").string()));
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 2u);  // the broken calibration, then the repeated line
  EXPECT_EQ(errors[0].rfind((broken / "split.txt").string() + ":1: ", 0), 0u) << errors[0];
  EXPECT_NE(errors[0].find((broken / "2011_09_26" / "calib_cam_to_cam.txt").string() +
                           ": 'P_rect_02' has 3 numbers"),
            std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("same image as line 1"), std::string::npos) << errors[1];
}

TEST(StereoManifest, Kitti2015OnTheSharedFrames) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = testing::SharedDir() / "data" / "kitti2015";
  const StereoManifest manifest = Kitti2015Manifest(root.string());
  EXPECT_TRUE(Errors(manifest).empty()) << Errors(manifest)[0];
  EXPECT_EQ(
      PairNames(manifest),
      (std::vector<std::string>{"training/000000_10", "training/000001_10", "training/000046_10"}));
  const ManifestPair& first = *manifest.lines[0].pair;
  EXPECT_EQ(first.left_path, Normal(root / "training/image_2/000000_10.png"));
  EXPECT_EQ(first.right_path, Normal(root / "training/image_3/000000_10.png"));
  EXPECT_FALSE(first.calibration) << "the shared frames come without calib_cam_to_cam";
  EXPECT_EQ(manifest.sha256.size(), 64u);
}

TEST(StereoManifest, Kitti2015CalibrationMissingRightImageAndNotAKittiFolder) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path shared = testing::SharedDir() / "data" / "kitti2015" / "training";
  const fs::path root = testing::MakeScratchDir("manifest_kitti2015");
  for (const char* name : {"000000_10.png", "000001_10.png"}) {
    fs::create_directories(root / "training" / "image_2");
    fs::create_directories(root / "training" / "image_3");
    fs::copy_file(shared / "image_2" / name, root / "training" / "image_2" / name);
  }
  fs::copy_file(shared / "image_3" / "000001_10.png", root / "training/image_3/000001_10.png");
  // KITTI 2015's calibration files have the raw days' format: borrow 2011_09_26's.
  const fs::path day = testing::SharedDir() / "data" / "kitti_raw" / "2011_09_26";
  for (const char* kind : {"cam_to_cam", "velo_to_cam"}) {
    fs::create_directories(root / "training" / (std::string("calib_") + kind));
    fs::copy_file(day / (std::string("calib_") + kind + ".txt"),
                  root / "training" / (std::string("calib_") + kind) / "000001.txt");
  }
  const StereoManifest manifest = Kitti2015Manifest(root.string());
  EXPECT_EQ(PairNames(manifest), (std::vector<std::string>{"training/000001_10"}));
  const ManifestPair& calibrated = *manifest.lines[1].pair;
  ASSERT_TRUE(calibrated.calibration);
  EXPECT_DOUBLE_EQ(calibrated.calibration->fx, 721.5377);
  EXPECT_NEAR(calibrated.calibration->baseline, (44.85728 + 339.5242) / 721.5377, 1e-12);
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(
      errors[0].find("missing right image " + Normal(root / "training/image_3/000000_10.png")),
      std::string::npos)
      << errors[0];
  EXPECT_EQ(manifest.lines[0].text, "training/000000_10");

  const std::string message = ThrownMessage([&] { Kitti2015Manifest(shared.string()); });
  EXPECT_NE(message.find(shared.string() + " is not a KITTI 2015 folder"), std::string::npos)
      << message;
}

TEST(StereoManifest, Middlebury2014OnTheSharedScenes) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = testing::SharedDir() / "data" / "middlebury";
  const StereoManifest manifest = Middlebury2014Manifest(root.string());
  // The 2005/2006 scenes (view1/view5, no calib.txt) are not 2014 scenes.
  EXPECT_EQ(PairNames(manifest), (std::vector<std::string>{"2014-MiddEval3-trainingQ/Motorcycle"}));
  EXPECT_TRUE(Errors(manifest).empty());
  const ManifestPair& motorcycle = *manifest.lines[0].pair;
  EXPECT_EQ(motorcycle.left_path, Normal(root / "2014-MiddEval3-trainingQ/Motorcycle/im0.png"));
  EXPECT_EQ(motorcycle.right_path, Normal(root / "2014-MiddEval3-trainingQ/Motorcycle/im1.png"));
  ASSERT_TRUE(motorcycle.calibration);
  EXPECT_DOUBLE_EQ(motorcycle.calibration->fx, 999.421);
  EXPECT_DOUBLE_EQ(motorcycle.calibration->baseline, 0.193001);
  EXPECT_DOUBLE_EQ(motorcycle.calibration->doffs, 32.778);

  // A root with a trailing slash, and a scene folder as the root (named after itself).
  EXPECT_EQ(PairNames(Middlebury2014Manifest(root.string() + "/")), PairNames(manifest));
  const fs::path scene = root / "2014-MiddEval3-trainingQ" / "Motorcycle";
  for (const std::string& scene_root : {scene.string(), scene.string() + "/"}) {
    const StereoManifest one = Middlebury2014Manifest(scene_root);
    EXPECT_EQ(PairNames(one), (std::vector<std::string>{"Motorcycle"})) << scene_root;
    EXPECT_EQ(one.lines[0].pair->left_path, motorcycle.left_path);
  }
}

TEST(StereoManifest, Middlebury2014BadOrMissingCalibration) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path shared =
      testing::SharedDir() / "data" / "middlebury" / "2014-MiddEval3-trainingQ" / "Motorcycle";
  const fs::path root = testing::MakeScratchDir("manifest_middlebury");
  for (const char* scene : {"broken", "uncalibrated"}) {
    fs::create_directories(root / scene);
    fs::copy_file(shared / "im0.png", root / scene / "im0.png");
    fs::copy_file(shared / "im1.png", root / scene / "im1.png");
  }
  WriteFile(root / "broken" / "calib.txt",
            "cam0=[999.421 0 294.182; 0 999.421 252.932; 0 0 1]\n"
            "doffs=32.778\nbaseline=about 19 cm\n");
  const StereoManifest manifest = Middlebury2014Manifest(root.string());
  EXPECT_EQ(PairNames(manifest), (std::vector<std::string>{"uncalibrated"}));
  EXPECT_FALSE(manifest.lines[1].pair->calibration);
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find((root / "broken" / "calib.txt").string() +
                           ": baseline 'about 19 cm' is not a number"),
            std::string::npos)
      << errors[0];

  const std::string empty = testing::MakeScratchDir("manifest_middlebury_empty").string();
  EXPECT_NE(ThrownMessage([&] { Middlebury2014Manifest(empty); }).find("holds no Middlebury"),
            std::string::npos);
}

// Ids name folders under export's output and rows of the store: one that would leave the
// folder, holds a NUL byte (a\0x and a\0y would both be stored as "a") or is not UTF-8 is a bad
// line, named with its line number; no two good lines share an id.
TEST(StereoManifest, RefusesIdsThatAreNotAFolderInsideTheOutput) {
  const fs::path dir = testing::MakeScratchDir("manifest_ids");
  for (const char* image : {"l.png", "r.png"}) WriteFile(dir / image, "x");
  const std::string nul_x("a\0x", 3), nul_y("a\0y", 3);
  WriteFile(dir / "pairs.csv",
            "id,left,right\n"
            "../../esc,l.png,r.png\n"
            "/abs,l.png,r.png\n" +
                nul_x + ",l.png,r.png\n" + nul_y +
                ",l.png,r.png\n"
                "\xfe\xff,l.png,r.png\n"
                "good/one,l.png,r.png\n"
                "good/one,l.png,r.png\n");
  const StereoManifest manifest = ReadStereoManifest((dir / "pairs.csv").string());
  EXPECT_EQ(PairNames(manifest), std::vector<std::string>{"good/one"});
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 6u);
  const std::string csv = (dir / "pairs.csv").string();
  const std::string expected[] = {csv + ":2: id '../../esc' cannot be a folder name: it has a '..'",
                                  csv + ":3: id '/abs' cannot be a folder name: it is an absolute",
                                  csv + ":4: the line holds a NUL byte",
                                  csv + ":5: the line holds a NUL byte",
                                  csv +
                                      ":6: id '\\xfe\\xff' cannot be a folder name: it is not "
                                      "valid UTF-8",
                                  csv + ":8: id 'good/one' is already used on line 7"};
  for (size_t i = 0; i < errors.size(); ++i) {
    EXPECT_EQ(errors[i].rfind(expected[i], 0), 0u) << errors[i];
  }
  // Bad lines' text, which names their failed rows, is printable UTF-8.
  for (const ManifestLine& line : manifest.lines) {
    EXPECT_EQ(line.error.find('\0'), std::string::npos);
  }
}

// An image that is a symbolic link loop is named as such, not as missing.
TEST(StereoManifest, ASymlinkLoopIsNotCalledMissing) {
  const fs::path dir = testing::MakeScratchDir("manifest_loop");
  WriteFile(dir / "r.png", "x");
  fs::create_symlink(dir / "b.png", dir / "a.png");
  fs::create_symlink(dir / "a.png", dir / "b.png");
  WriteFile(dir / "pairs.csv", "id,left,right\nloop,a.png,r.png\n");
  const std::vector<std::string> errors = Errors(ReadStereoManifest((dir / "pairs.csv").string()));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("left image " + (dir / "a.png").string() +
                           " cannot be read: Too many levels of symbolic links"),
            std::string::npos)
      << errors[0];
}

}  // namespace
}  // namespace depth_hints
