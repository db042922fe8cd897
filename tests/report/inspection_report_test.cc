// Tables (text, CSV, HTML) and the text / JSON / CSV forms of an inspection.
#include "report/inspection_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "report/report_table.h"
#include "report_test_store.h"
#include "store/store_identity.h"

namespace depth_hints {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

TEST(ReportTable, AlignsNumberColumnsRightAndTextLeft) {
  ReportTable table{"Title", "a note", {"name", "count"}, {{"a", "5"}, {"longer", "12.5%"}}};
  const std::vector<std::string> lines = Lines(FormatTableText(table));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "Title");
  EXPECT_EQ(lines[1], "  a note");
  EXPECT_EQ(lines[2], "  name   count");
  EXPECT_EQ(lines[3], "  a          5");
  EXPECT_EQ(lines[4], "  longer 12.5%");
}

TEST(ReportTable, QuotesCsvCellsAndEscapesHtml) {
  ReportTable table{"T <1>", "", {"a", "b"}, {{"x,y", "say \"hi\""}, {"<b>&'", "2"}}};
  EXPECT_EQ(FormatTableCsv(table), "a,b\r\n\"x,y\",\"say \"\"hi\"\"\"\r\n<b>&',2\r\n");
  const std::string html = FormatTableHtml(table);
  EXPECT_NE(html.find("<h2 id=\"t-1\">T &lt;1&gt;</h2>"), std::string::npos) << html;
  EXPECT_EQ(HtmlAnchor("Lowest coverage (2xN = 3xN)"), "lowest-coverage-2xn-3xn");
  EXPECT_NE(html.find("<td>&lt;b&gt;&amp;&#39;</td><td class=\"n\">2</td>"), std::string::npos)
      << html;
  EXPECT_EQ(html.find("<b>"), std::string::npos) << html;
}

class InspectionReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto path = testing::MakeScratchDir("inspection_report") / "hints.h5";
    testing::WriteTestStore(path, "/nowhere");
    const HintStoreReader store(path.string());
    inspection_ = InspectStore(store, path.string(), {});
  }
  StoreInspection inspection_;
};

TEST_F(InspectionReportTest, JsonHoldsEveryGroupWithItsStatistics) {
  const nlohmann::json json = nlohmann::json::parse(InspectionJson(inspection_));
  EXPECT_EQ(json["blind_band_columns"], 32);
  EXPECT_EQ(json["sweep"], nlohmann::json::array({"1x16", "3x32"}));
  const nlohmann::json& all = json["all"];
  EXPECT_EQ(all["images"], 5);
  EXPECT_EQ(all["failed"], 1);
  EXPECT_DOUBLE_EQ(all["coverage"]["mean"].get<double>(), inspection_.all.coverage.mean);
  EXPECT_EQ(all["hints"]["blind_band"]["holes"], 512);
  EXPECT_EQ(all["hints"]["elsewhere"]["holes"], 1);
  EXPECT_EQ(all["hints"]["settings"][1]["pixels"], 384);
  EXPECT_DOUBLE_EQ(all["hints"]["disparity_px"]["p50"].get<double>(), 1.0);
  const std::vector<uint64_t> histogram = all["hints"]["disparity_px"]["histogram_1px"];
  ASSERT_GE(histogram.size(), 9u);
  EXPECT_EQ(histogram[1], 512u);  // raw 16..31
  EXPECT_EQ(histogram[2], 256u);
  EXPECT_EQ(histogram[4], 127u);
  EXPECT_EQ(histogram[8], 128u);
  ASSERT_EQ(json["sequences"].size(), 2u);
  EXPECT_EQ(json["sequences"][1]["pending"], 1);
  EXPECT_EQ(json["failed"][0]["error"], "input missing");
  EXPECT_EQ(json["lowest_coverage"][0]["image"], std::string(testing::kSequenceA) + " 0 l");
}

// A store can hold megabytes in a text attribute: the header shows the start and the length.
TEST_F(InspectionReportTest, TheHeaderCutsHugeTextAttributes) {
  inspection_.attributes.tool_version = std::string(1 << 20, 'v');
  inspection_.attributes.split_path = std::string(1 << 20, 's');
  for (const std::string& line : InspectionHeader(inspection_)) {
    EXPECT_LT(line.size(), 1000u) << line.substr(0, 200);
  }
  EXPECT_NE(InspectionHeader(inspection_)[3].find("... (1048576 bytes)"), std::string::npos);
  StoreAttributes other = inspection_.attributes;
  other.tool_version = "0.9";
  const std::string difference = AttributeDifference(inspection_.attributes, "a", other, "b");
  EXPECT_LT(difference.size(), 1000u) << difference.substr(0, 200);
  EXPECT_EQ(difference.rfind("tool_version is 'vvv", 0), 0u) << difference.substr(0, 200);
}

TEST_F(InspectionReportTest, CsvHasOneRowPerGroupAndAColumnPerSetting) {
  const std::vector<std::string> lines = Lines(InspectionCsv(inspection_));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("group,images,done,failed,pending,coverage_mean", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(",share_1x16,share_3x32\r"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1].rfind("all,5,3,1,1,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[3].rfind(std::string(testing::kSequenceB) + ",3,1,1,1,1,1,", 0), 0u) << lines[3];
}

TEST_F(InspectionReportTest, TextShowsTheTablesAndNamesTheWorstImages) {
  const std::string text = InspectionText(inspection_);
  for (const char* expected :
       {"5 images (3 done, 1 failed, 1 pending) in 2 sequences, hints 64x8",
        "blind band: the first 32 columns", "none can in the first 16", "Images and coverage",
        "Holes and distributions", "Sweep settings", "Lowest coverage",
        "Most holes outside the blind band", "Failed images", "input missing",
        "2011_09_26_drive_0002_sync", "2011_09_26/2011_09_26_drive_0001_sync 0 r"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected << " in\n" << text;
  }
  // The holes row of "all": 66.7% in the band, 0.1% elsewhere.
  EXPECT_NE(text.find("66.7%"), std::string::npos) << text;
  EXPECT_NE(text.find("0.1%"), std::string::npos) << text;
}

}  // namespace
}  // namespace depth_hints
