// Charts, hint sheets and the picture folder of the inspect report.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "dataset/kitti_layout.h"
#include "image/image_io.h"
#include "report/bar_chart.h"
#include "report/colour_scale.h"
#include "report/hint_picture.h"
#include "report/inspection_pictures.h"
#include "report_test_store.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// Height in pixels of the column of `colour` through x (its pixels counted).
int ColumnHeight(const cv::Mat& image, int x, const cv::Scalar& colour) {
  const cv::Vec3b wanted(static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]),
                         static_cast<uchar>(colour[2]));
  int count = 0;
  for (int y = 0; y < image.rows; ++y) count += image.at<cv::Vec3b>(y, x) == wanted;
  return count;
}

// The x of the middle of the widest run of `colour` along the row where it is widest.
int RunCentre(const cv::Mat& image, const cv::Scalar& colour) {
  const cv::Vec3b wanted(static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]),
                         static_cast<uchar>(colour[2]));
  int best_length = 0, best_centre = -1;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0, run = 0; x <= image.cols; ++x) {
      if (x < image.cols && image.at<cv::Vec3b>(y, x) == wanted) {
        ++run;
      } else {
        if (run > best_length) {
          best_length = run;
          best_centre = x - run / 2 - 1;
        }
        run = 0;
      }
    }
  }
  return best_centre;
}

TEST(BarChart, DrawsBarsInProportionToTheirValues) {
  BarChart chart;
  chart.title = "t";
  chart.values = {1, 2, 4};
  chart.bar_labels = {"a", "b", "c"};
  chart.colours = {{10, 200, 30}, {200, 30, 10}, {30, 10, 200}};
  const cv::Mat image = DrawBarChart(chart, {600, 400});
  ASSERT_EQ(image.size(), cv::Size(600, 400));
  int heights[3];
  for (int i = 0; i < 3; ++i) {
    const int centre = RunCentre(image, chart.colours[i]);
    ASSERT_GE(centre, 0) << "bar " << i << " not drawn";
    heights[i] = ColumnHeight(image, centre, chart.colours[i]);
  }
  EXPECT_GT(heights[0], 20);
  EXPECT_NEAR(heights[1], 2 * heights[0], 2);
  EXPECT_NEAR(heights[2], 4 * heights[0], 3);
}

TEST(BarChart, RefusesLabelsThatDoNotMatchTheValues) {
  BarChart chart;
  chart.values = {1, 2};
  chart.bar_labels = {"only one"};
  EXPECT_THROW(DrawBarChart(chart), std::invalid_argument);
  chart.bar_labels.clear();
  chart.edge_labels = {"0", "1"};  // needs three
  EXPECT_THROW(DrawBarChart(chart), std::invalid_argument);
  chart.values.clear();
  chart.edge_labels.clear();
  EXPECT_THROW(DrawBarChart(chart), std::invalid_argument);
}

// The rows of column x whose colour is within `tolerance` (per channel) of `colour`.
std::vector<int> RowsNear(const cv::Mat& image, int x, const cv::Scalar& colour, int tolerance) {
  std::vector<int> rows;
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b pixel = image.at<cv::Vec3b>(y, x);
    bool near = true;
    for (int c = 0; c < 3; ++c) near = near && std::abs(pixel[c] - colour[c]) <= tolerance;
    if (near) rows.push_back(y);
  }
  return rows;
}

TEST(LineChart, DrawsEachSeriesAtItsValuesOnTheBarChartsAxes) {
  LineChart chart;
  chart.title = "t";
  chart.series = {{"low", {0.0, 0.5, 1.0}, {1.0, 1.0, 1.0}, {200, 30, 10}},
                  {"high", {0.0, 0.5, 1.0}, {3.0, 3.0, std::nan("")}, {10, 30, 200}}};
  const cv::Mat image = DrawLineChart(chart, {600, 400});
  ASSERT_EQ(image.size(), cv::Size(600, 400));
  const std::vector<int> low = RowsNear(image, 300, chart.series[0].colour, 30);
  const std::vector<int> high = RowsNear(image, 300, chart.series[1].colour, 30);
  ASSERT_FALSE(low.empty());
  ASSERT_FALSE(high.empty());
  // Above the plot's bottom (y = 336), 3 is three times as high as 1.
  const double low_height = 336 - (low.front() + low.back()) / 2.0;
  const double high_height = 336 - (high.front() + high.back()) / 2.0;
  EXPECT_GT(low_height, 20);
  EXPECT_NEAR(high_height, 3 * low_height, 4);
  // The NaN leaves a gap: no "high" line between x = 0.5 and 1 (column 450), but "low" is there.
  EXPECT_TRUE(RowsNear(image, 450, chart.series[1].colour, 30).empty()) << "a line through a NaN";
  EXPECT_FALSE(RowsNear(image, 450, chart.series[0].colour, 30).empty());
}

TEST(LineChart, RefusesSeriesWithoutPointsOrOfUnequalLength) {
  LineChart chart;
  EXPECT_THROW(DrawLineChart(chart), std::invalid_argument);
  chart.series = {{"a", {0.0, 1.0}, {1.0}, {0, 0, 0}}};
  EXPECT_THROW(DrawLineChart(chart), std::invalid_argument);
  chart.series = {{"a", {0.0}, {std::nan("")}, {0, 0, 0}}};
  EXPECT_THROW(DrawLineChart(chart), std::invalid_argument);
}

TEST(HintPicture, SettingColoursAreDistinctAndNeverBlack) {
  for (const size_t settings : {12, 19, 40}) {
    for (size_t a = 0; a < settings; ++a) {
      const cv::Scalar colour = SettingColour(a, settings);
      EXPECT_GT(colour[0] + colour[1] + colour[2], 60) << a << " of " << settings;
      for (size_t b = 0; b < a && settings <= 19; ++b) {
        EXPECT_NE(colour, SettingColour(b, settings)) << a << " and " << b;
      }
    }
  }
  cv::Mat setting(1, 3, CV_8UC1);
  setting.at<uint8_t>(0, 0) = 1;
  setting.at<uint8_t>(0, 1) = kHoleSetting;
  setting.at<uint8_t>(0, 2) = 0;
  const cv::Mat coloured = ColourMapSettings(setting, 2);
  const cv::Scalar one = SettingColour(1, 2);
  EXPECT_EQ(coloured.at<cv::Vec3b>(0, 0), cv::Vec3b(one[0], one[1], one[2]));
  EXPECT_EQ(coloured.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 0));
}

TEST(HintPicture, DisparityColoursSaturateAtTheTopOfTheScale) {
  cv::Mat disparity = (cv::Mat_<float>(1, 4) << 0.f, 5.f, 10.f, 40.f);
  const cv::Mat coloured = ColourMapDisparity(disparity, 10.f);
  EXPECT_EQ(coloured.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(coloured.at<cv::Vec3b>(0, 2), coloured.at<cv::Vec3b>(0, 3));
  EXPECT_NE(coloured.at<cv::Vec3b>(0, 1), coloured.at<cv::Vec3b>(0, 2));
  cv::Mat many(1, 200, CV_32F);
  for (int x = 0; x < 200; ++x) many.at<float>(0, x) = static_cast<float>(x);
  EXPECT_FLOAT_EQ(DisparityScaleTop(many), 198.f);  // rank 197 of the 199 positive values
}

// The brightness (sum of B, G, R) of pixel x of row 0.
int Brightness(const cv::Mat& bgr, int x) {
  const cv::Vec3b pixel = bgr.at<cv::Vec3b>(0, x);
  return pixel[0] + pixel[1] + pixel[2];
}

TEST(ColourScale, NearIsBrightInEveryUnitAndValuesOutsideTheRangeSaturate) {
  const cv::Mat values = (cv::Mat_<float>(1, 6) << 0.f, 2.f, 4.f, 6.f, 100.f, NAN);
  for (const MapUnitsInfo& info : MapUnitsList()) {
    const cv::Mat coloured = ColourScale{info.units, 2.f, 6.f, "magma"}.Colour(values);
    EXPECT_EQ(coloured.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0)) << info.name << ": 0 is none";
    EXPECT_EQ(coloured.at<cv::Vec3b>(0, 5), cv::Vec3b(0, 0, 0)) << info.name << ": NaN is none";
    EXPECT_EQ(coloured.at<cv::Vec3b>(0, 3), coloured.at<cv::Vec3b>(0, 4)) << info.name;
    if (info.units == MapUnits::kDepth) {  // a small depth is near
      EXPECT_GT(Brightness(coloured, 1), Brightness(coloured, 2)) << info.name;
      EXPECT_GT(Brightness(coloured, 2), Brightness(coloured, 3)) << info.name;
    } else {
      EXPECT_LT(Brightness(coloured, 1), Brightness(coloured, 2)) << info.name;
      EXPECT_LT(Brightness(coloured, 2), Brightness(coloured, 3)) << info.name;
    }
    EXPECT_EQ(FindMapUnits(info.name), info.units);
  }
  EXPECT_FALSE(FindMapUnits("metres"));
  // Each named map colours differently; gray is grey.
  std::set<std::vector<uchar>> seen;
  for (const std::string& name : ColourMapNames()) {
    const cv::Mat coloured = ColourScale{MapUnits::kDisparity, 0.f, 6.f, name}.Colour(values);
    seen.insert(std::vector<uchar>(coloured.datastart, coloured.dataend));
  }
  EXPECT_EQ(seen.size(), ColourMapNames().size());
  const cv::Vec3b grey =
      ColourScale{MapUnits::kDisparity, 0.f, 6.f, "gray"}.Colour(values).at<cv::Vec3b>(0, 2);
  EXPECT_TRUE(grey[0] == grey[1] && grey[1] == grey[2]) << grey;
  EXPECT_THROW(ColourScale({MapUnits::kDepth, 0.f, 1.f, "rainbow"}).Colour(values),
               std::invalid_argument);
  EXPECT_THROW(ColourScale({MapUnits::kDepth, 2.f, 2.f, "magma"}).Colour(values),
               std::invalid_argument);
}

TEST(ColourScale, TheAutomaticScaleSpansThePercentilesOfTheValues) {
  cv::Mat values(1, 201, CV_32F);
  for (int x = 0; x < 201; ++x) values.at<float>(0, x) = static_cast<float>(x);  // 200 values > 0
  const ColourScale disparity = AutomaticScale(values, MapUnits::kDisparity);
  EXPECT_FLOAT_EQ(disparity.low, 0.f);
  EXPECT_FLOAT_EQ(disparity.high, 199.f);  // rank 198 of 1..200
  const ColourScale depth = AutomaticScale(values, MapUnits::kDepth, "turbo");
  EXPECT_FLOAT_EQ(depth.low, 3.f);  // rank 2
  EXPECT_FLOAT_EQ(depth.high, 199.f);
  EXPECT_EQ(depth.colour_map, "turbo");
  const ColourScale empty = AutomaticScale(cv::Mat::zeros(2, 2, CV_32F), MapUnits::kDepth);
  EXPECT_LT(empty.low, empty.high);
}

TEST(ColourScale, PixelsWithoutAValueTakeTheChosenColourElseBlack) {
  const cv::Mat values = (cv::Mat_<float>(1, 4) << 0.f, std::nanf(""), 0.01f, 1.f);
  const cv::Mat black = ColourScale{MapUnits::kDepth, 0.01f, 1.f, "magma"}.Colour(values);
  EXPECT_EQ(black.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_LE(cv::norm(black.at<cv::Vec3b>(0, 3)), 5.0) << "the far end of magma is nearly black";

  const std::optional<NoValueColour> orange = ParseNoValueColour("#FF8000");
  ASSERT_TRUE(orange.has_value());
  const cv::Mat marked = ColourScale{MapUnits::kDepth, 0.01f, 1.f, "magma"}.Colour(values, *orange);
  EXPECT_EQ(marked.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 128, 255));  // BGR
  EXPECT_EQ(marked.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 128, 255));
  EXPECT_EQ(marked.at<cv::Vec3b>(0, 3), black.at<cv::Vec3b>(0, 3)) << "values keep their colour";
  EXPECT_EQ(ParseNoValueColour("white")->bgr, cv::Scalar::all(255));
  EXPECT_EQ(ParseNoValueColour("gray")->bgr, cv::Scalar::all(128));
  for (const char* bad : {"orange", "#ff80", "#ff80001", "ff8000", "#gg0000", "#+1+2+3", ""}) {
    EXPECT_FALSE(ParseNoValueColour(bad).has_value()) << bad;
  }
}

TEST(HintPicture, PanelsShareOneScaleAndTheTruthOverlayMarksPointsWithoutAHint) {
  cv::Mat input(16, 128, CV_8UC3, cv::Scalar(0, 255, 0));
  const cv::Mat near(16, 128, CV_32F, cv::Scalar(8.f)), far(16, 128, CV_32F, cv::Scalar(2.f));
  HintPictureStyle style;
  style.scale = ColourScale{MapUnits::kDisparity, 0.f, 8.f, "magma"};
  style.unit_label = "px";
  const cv::Mat one = HintPicture("title", input, {{"a", near}}, style);
  const cv::Mat two = HintPicture("title", input, {{"a", near}, {"b", far}}, style);
  EXPECT_EQ(one.cols, 768);                     // 128 px enlarged 6 times
  EXPECT_EQ(two.rows - one.rows, 16 * 6 + 26);  // a second map and its caption
  HintPictureStyle untitled = style;
  untitled.title = false;
  EXPECT_EQ(one.rows - HintPicture("title", input, {{"a", near}}, untitled).rows, 34);
  // The same colours for the same values in both panels: the second map is darker (farther).
  const int first_map_y = 34 + 16 * 6 + 26 + 40;
  const int second_map_y = first_map_y + 16 * 6 + 26;
  const cv::Vec3b first = two.at<cv::Vec3b>(first_map_y, 300);
  const cv::Vec3b second = two.at<cv::Vec3b>(second_map_y, 300);
  EXPECT_GT(first[0] + first[1] + first[2], second[0] + second[1] + second[2]);

  cv::Mat error(16, 128, CV_32F, cv::Scalar(NAN));
  error.at<float>(8, 10) = -1.f;  // truth without a hint: white
  error.at<float>(8, 100) = 0.f;  // an exact hint: the bottom of the colour bar, not black
  const TruthOverlay overlay{"abs rel", error, 0.25f, "abs rel"};
  const cv::Mat with = HintPicture("title", input, {{"a", near}}, style, &overlay);
  const int overlay_y = one.rows + 26 + 8 * 6 + 3;
  EXPECT_EQ(with.at<cv::Vec3b>(overlay_y, 10 * 6 + 3), cv::Vec3b(255, 255, 255));
  const cv::Vec3b exact = with.at<cv::Vec3b>(overlay_y, 100 * 6 + 3);
  const cv::Vec3b background = with.at<cv::Vec3b>(overlay_y, 50 * 6);
  EXPECT_NE(exact, background);
  EXPECT_NE(exact, cv::Vec3b(255, 255, 255));
  EXPECT_THROW(HintPicture("t", input, {{"a", near}, {"b", cv::Mat(8, 8, CV_32F)}}, style),
               std::invalid_argument);
  const TruthOverlay small{"x", cv::Mat(8, 8, CV_32F), 1.f, ""};
  EXPECT_THROW(HintPicture("t", input, {{"a", near}}, style, &small), std::invalid_argument);
}

TEST(HintPicture, SheetIsWideEnoughAndSaysWhenTheInputIsMissing) {
  const FusedHint hint = testing::TestHint(0);
  const std::vector<std::string> names = {"1x16", "3x32"};
  const cv::Mat without = HintSheet("title", "subtitle", {}, "input image not found", hint, names);
  cv::Mat input(16, 128, CV_8UC3, cv::Scalar(0, 255, 0));  // pure green, RGB
  const cv::Mat with = HintSheet("title", "subtitle", input, "", hint, names);
  EXPECT_EQ(with.cols, 768);  // 64 px hints enlarged 12 times
  EXPECT_EQ(with.size(), without.size());
  // The input panel is green (BGR (0,255,0)) only when there is an input.
  EXPECT_GT(ColumnHeight(with, 100, {0, 255, 0}), 8 * 12 - 2);
  EXPECT_EQ(ColumnHeight(without, 100, {0, 255, 0}), 0);
  FusedHint wrong = hint;
  wrong.setting.convertTo(wrong.setting, CV_16U);
  EXPECT_THROW(HintSheet("t", "s", {}, "", wrong, names), std::invalid_argument);
}

TEST(HintPicture, SheetDrawsTheConfidenceMapFromTheStoredValues) {
  const std::vector<std::string> names = {"1x16", "3x32"};
  const FusedHint plain = testing::TestHint(0);
  const FusedHint with = testing::TestHintWithConfidence(0);
  const cv::Mat without_map = HintSheet("t", "s", {}, "none", plain, names);
  const cv::Mat with_map = HintSheet("t", "s", {}, "none", with, names, {"scale words", "", {}});
  ASSERT_GT(with_map.rows, without_map.rows + 8 * 12);
  // Everything above the map is the same; below the caption, the map is the confidence colour-
  // mapped, enlarged 12 times.
  EXPECT_EQ(cv::norm(with_map.rowRange(0, without_map.rows), without_map, cv::NORM_INF), 0);
  const int map_top = without_map.rows + 26;  // one caption
  const cv::Mat expected = ColourMapConfidence(with.confidence);
  for (const cv::Point hint_pixel : {cv::Point(40, 3), cv::Point(63, 7), cv::Point(5, 2)}) {
    const cv::Point at(hint_pixel.x * 12 + 6, map_top + hint_pixel.y * 12 + 6);
    EXPECT_EQ(with_map.at<cv::Vec3b>(at), expected.at<cv::Vec3b>(hint_pixel)) << hint_pixel;
  }
  EXPECT_EQ(expected.at<cv::Vec3b>(3, 5), cv::Vec3b(0, 0, 0));  // no hint there: black
  // Another confidence draws another map; brighter for higher values.
  FusedHint other = with;
  other.confidence.setTo(255, other.confidence > 0);
  const cv::Mat other_map = HintSheet("t", "s", {}, "none", other, names, {"scale words", "", {}});
  ASSERT_EQ(other_map.size(), with_map.size());
  const cv::Vec3b low = with_map.at<cv::Vec3b>(map_top + 18, 40 * 12 + 6);  // confidence 161
  const cv::Vec3b high = other_map.at<cv::Vec3b>(map_top + 18, 40 * 12 + 6);
  EXPECT_GT(high[0] + high[1] + high[2], low[0] + low[1] + low[2]);
  // A confidence of the wrong size is refused.
  FusedHint wrong = with;
  wrong.confidence = wrong.confidence(cv::Rect(0, 0, 8, 8)).clone();
  EXPECT_THROW(HintSheet("t", "s", {}, "", wrong, names), std::invalid_argument);
}

TEST(HintPicture, SheetDrawsTheChartsItIsGivenBelowTheMap) {
  const std::vector<std::string> names = {"1x16", "3x32"};
  const FusedHint hint = testing::TestHintWithConfidence(0);
  SheetExtras extras{"scale", "the note", {}};
  const cv::Mat no_charts = HintSheet("t", "s", {}, "none", hint, names, extras);
  LineChart chart;
  chart.title = "curve";
  chart.series = {{"curve", {0.0, 0.5}, {0.2, 0.1}, {10, 30, 200}}};
  extras.charts = {chart, chart};
  const cv::Mat two_charts = HintSheet("t", "s", {}, "none", hint, names, extras);
  const cv::Mat one_chart = DrawLineChart(chart, {768, 360});
  ASSERT_EQ(two_charts.rows, no_charts.rows + 2 * one_chart.rows);
  EXPECT_EQ(cv::norm(two_charts.rowRange(no_charts.rows, no_charts.rows + one_chart.rows),
                     one_chart, cv::NORM_INF),
            0);
}

TEST(InspectionPictures, ConfidenceMapsCurvesAndTheirTableWhenTheStoreHasAConfidence) {
  const fs::path dir = testing::MakeScratchDir("inspection_confidence");
  const fs::path store_path = dir / "hints.h5";
  testing::WriteTestStore(store_path, (dir / "kitti").string(), /*confidence=*/true);
  const HintStoreReader store(store_path.string());
  const StoreInspection inspection = InspectStore(store, store_path.string(), {});
  PictureOptions options;
  options.rows = PictureRows(inspection);
  ASSERT_EQ(options.rows, (std::vector<size_t>{0, 1, 3}));
  std::vector<size_t> asked;
  options.confidence_curves = [&asked](size_t row) {
    asked.push_back(row);
    ConfidenceCurves curves;
    if (row != 0) {
      curves.summary = "no ground truth here";
      return curves;
    }
    LineChart chart;
    chart.title = "curve of row 0";
    chart.series = {{"curve", {0.0, 0.5}, {0.2, 0.1}, {10, 30, 200}}};
    curves.charts = {chart};
    curves.summary = "EPE AUSE 0.1234";
    return curves;
  };
  options.dir = (dir / "with").string();
  const WrittenPictures with = WriteInspectionPictures(store, inspection, options);
  EXPECT_EQ(asked, options.rows);
  options.confidence_curves = {};
  options.dir = (dir / "without").string();
  const WrittenPictures without = WriteInspectionPictures(store, inspection, options);
  ASSERT_EQ(with.pictures.size(), 6u);
  ASSERT_EQ(without.pictures.size(), 6u);
  // Row 0's sheet has the chart (768 px wide sheets: charts 360 px high), row 1's only the note.
  const cv::Mat row0 = cv::imread(with.pictures[3]), row1 = cv::imread(with.pictures[4]);
  const cv::Mat row0_plain = cv::imread(without.pictures[3]);
  EXPECT_EQ(row0.rows - row0_plain.rows, 360);
  EXPECT_EQ(row1.rows, row0_plain.rows);
  const auto read = [](const std::string& path) {
    std::ifstream file(path);
    return std::string((std::istreambuf_iterator<char>(file)), {});
  };
  const std::string page = read(with.index_html);
  EXPECT_NE(page.find("<h2 id=\"confidence\">Confidence</h2>"), std::string::npos);
  EXPECT_NE(page.find(testing::kTestConfidenceScale), std::string::npos);
  EXPECT_NE(page.find("<td>EPE AUSE 0.1234</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>no ground truth here</td>"), std::string::npos);
  EXPECT_NE(read(without.index_html).find("no ground truth was given"), std::string::npos);
}

TEST(InspectionPictures, AStoreWithoutConfidenceHasNoMapNoCurvesAndNoConfidenceTable) {
  const fs::path dir = testing::MakeScratchDir("inspection_no_confidence");
  const fs::path store_path = dir / "hints.h5";
  testing::WriteTestStore(store_path, (dir / "kitti").string());
  const HintStoreReader store(store_path.string());
  const StoreInspection inspection = InspectStore(store, store_path.string(), {});
  PictureOptions options;
  options.dir = (dir / "report").string();
  options.rows = PictureRows(inspection);
  bool asked = false;
  options.confidence_curves = [&asked](size_t) {
    asked = true;
    return ConfidenceCurves{};
  };
  const WrittenPictures written = WriteInspectionPictures(store, inspection, options);
  EXPECT_FALSE(asked);
  const cv::Mat sheet = cv::imread(written.pictures[3]);
  const cv::Mat expected = HintSheet("a", "b", {}, "c", store.ReadHint(0), {"1x16", "3x32"});
  EXPECT_EQ(sheet.rows, expected.rows);
  std::ifstream file(written.index_html);
  const std::string page((std::istreambuf_iterator<char>(file)), {});
  EXPECT_EQ(page.find("Confidence"), std::string::npos);
}

TEST(InspectionPictures, WritesChartsSheetsAndAPageShowingThemAll) {
  const fs::path dir = testing::MakeScratchDir("inspection_pictures");
  const fs::path kitti = dir / "kitti";
  // Input images for rows 0 and 1 only: row 3's is missing.
  for (const size_t row : {0, 1}) {
    const ImageRecord record = testing::TestStoreRecord(row);
    const fs::path stem =
        KittiImageStem(kitti.string(), record.id.sequence, record.id.frame, record.id.side);
    fs::create_directories(stem.parent_path());
    WriteRgbPng(stem.string() + ".png", cv::Mat(16, 128, CV_8UC3, cv::Scalar(90, 140, 200)));
  }
  const fs::path store_path = dir / "hints.h5";
  testing::WriteTestStore(store_path, kitti.string());
  const HintStoreReader store(store_path.string());
  const StoreInspection inspection = InspectStore(store, store_path.string(), {});
  PictureOptions options;
  options.dir = (dir / "report").string();
  options.rows = PictureRows(inspection);
  EXPECT_EQ(options.rows, (std::vector<size_t>{0, 1, 3}));

  const WrittenPictures written = WriteInspectionPictures(store, inspection, options);
  ASSERT_EQ(written.pictures.size(), 6u);
  ASSERT_EQ(written.warnings.size(), 1u);
  EXPECT_NE(written.warnings[0].find("2011_09_26_drive_0002_sync 6 l"), std::string::npos)
      << written.warnings[0];
  std::ifstream page_file(written.index_html);
  const std::string page((std::istreambuf_iterator<char>(page_file)), {});
  for (const std::string& picture : written.pictures) {
    const cv::Mat image = cv::imread(picture);
    EXPECT_GE(image.cols, 768) << picture;
    const std::string relative = fs::relative(picture, options.dir).generic_string();
    EXPECT_NE(page.find("src=\"" + relative + "\""), std::string::npos) << relative;
  }
  EXPECT_NE(page.find("<td>2011_09_26_drive_0001_sync</td>"), std::string::npos);
  EXPECT_NE(page.find("input missing"), std::string::npos);
  EXPECT_EQ(page.find("http"), std::string::npos) << "the page must not load anything";
}

}  // namespace
}  // namespace depth_hints
