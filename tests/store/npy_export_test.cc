#include "store/npy_export.h"

#include <fmt/format.h>

#include <filesystem>
#include <random>

#include "store/hint_export.h"
#include "store/hint_store_reader.h"
#include "store/store_attributes.h"
#include "store_test_data.h"

namespace depth_hints::testing {
namespace {

cv::Mat RandomDepth(std::mt19937& rng, cv::Size size) {
  cv::Mat depth(size, CV_32FC1);
  std::uniform_real_distribution<float> value(0.5f, 300.f);
  std::bernoulli_distribution hole(0.3);
  for (float& pixel : cv::Mat_<float>(depth)) pixel = hole(rng) ? 0.f : value(rng);
  return depth;
}

// numpy.save of the same float32 (1, H, W) array writes exactly our bytes, and np.load reads
// our file back as that array.
TEST(NpyExportTest, WritesWhatNumpySaveWrites) {
  const auto dir = MakeScratchDir("npy_numpy");
  std::mt19937 rng(1);
  const TestStore store = WriteTestStore(dir, {1024, 320}, 1, 2);
  std::vector<std::pair<std::string, cv::Mat>> cases = {
      {"store_depth", HintStoreReader(store.path).ReadDepth(0)},
      {"trainer_size", RandomDepth(rng, {640, 192})},
      {"tiny", RandomDepth(rng, {5, 3})},
      {"one", RandomDepth(rng, {1, 1})},
      {"wide", RandomDepth(rng, {123456, 2})}};
  const cv::Mat whole = RandomDepth(rng, {40, 30});
  cases.emplace_back("view", whole(cv::Rect(3, 4, 25, 20)));

  std::string python_cases;
  for (const auto& [name, depth] : cases) {
    WriteNpyDepth((dir / (name + ".ours.npy")).string(), depth);
    const cv::Mat continuous = depth.clone();
    WriteBytes(dir / (name + ".f32"), continuous.data, continuous.total() * sizeof(float));
    python_cases += fmt::format("('{}', {}, {}), ", name, depth.rows, depth.cols);
  }
  std::string output;
  ASSERT_EQ(RunPython(dir,
                      R"(
import numpy as np
print('numpy', np.__version__)
for name, h, w in [)" + python_cases +
                          R"(]:
    a = np.fromfile(name + '.f32', '<f4').reshape(1, h, w)
    np.save(name + '.numpy.npy', a)
    b = np.load(name + '.ours.npy')
    assert b.dtype == np.float32 and b.shape == (1, h, w) and b.flags.c_contiguous, name
    assert np.array_equal(b[0].view(np.uint32), a[0].view(np.uint32)), name
print('loaded', name)
)",
                      &output),
            0)
      << output;
  std::cout << "[ INFO     ] compared with " << output.substr(0, output.find('\n')) << "\n";
  for (const auto& [name, depth] : cases) {
    const std::string ours = ReadBytes(dir / (name + ".ours.npy"));
    const std::string numpy = ReadBytes(dir / (name + ".numpy.npy"));
    EXPECT_EQ(ours.size(), numpy.size()) << name;
    EXPECT_TRUE(ours == numpy) << name << ": files differ";
  }
  const std::string reference = ReadBytes(dir / "store_depth.ours.npy");
  const size_t header_length = static_cast<uint8_t>(reference[8]) |
                               static_cast<size_t>(static_cast<uint8_t>(reference[9])) << 8;
  EXPECT_EQ(10 + header_length, 128u);
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 320, 1024), }";
  EXPECT_EQ(reference.substr(10, dict.size()), dict);
}

TEST(NpyExportTest, ExportsDoneRowsInTheReferenceLayout) {
  const auto dir = MakeScratchDir("npy_export");
  const TestStore store = WriteTestStore(dir, {48, 16}, 12, 3);
  const HintStoreReader reader(store.path);
  const std::filesystem::path out = dir / "hints";
  size_t done = 0;
  for (const ImageRecord& record : store.records) done += record.status == ImageStatus::kDone;
  ASSERT_GT(done, 0u);
  ASSERT_LT(done, store.records.size());
  const HintExport exported = ExportHints(reader, out.string());
  EXPECT_EQ(exported.written, done);
  EXPECT_EQ(exported.without_hint.size(), store.records.size() - done);

  OutputRule replace;  // one expected file, written again for every row
  replace.overwrite = true;
  for (size_t row = 0; row < store.records.size(); ++row) {
    const ImageRecord& record = store.records[row];
    const std::filesystem::path file = out / record.id.sequence / CameraFolder(record.id.side) /
                                       (FrameFileStem(record.id.frame) + ".npy");
    if (record.status != ImageStatus::kDone) {
      EXPECT_FALSE(std::filesystem::exists(file)) << file;
      continue;
    }
    const std::filesystem::path expected = dir / "expected.npy";
    WriteNpyDepth(expected.string(), reader.ReadDepth(row), replace);
    EXPECT_TRUE(ReadBytes(file) == ReadBytes(expected)) << file;
  }
}

TEST(NpyExportTest, ErrorsNameTheFile) {
  const auto dir = MakeScratchDir("npy_errors");
  const std::string missing_dir = (dir / "no_such_dir" / "depth.npy").string();
  try {
    WriteNpyDepth(missing_dir, cv::Mat(2, 2, CV_32FC1, cv::Scalar(1.f)));
    ADD_FAILURE() << "no OutputError";
  } catch (const OutputError& error) {
    EXPECT_NE(std::string(error.what()).find(missing_dir), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("No such file or directory"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(WriteNpyDepth((dir / "wrong_type.npy").string(), cv::Mat(2, 2, CV_16SC1)),
               StoreError);

  const TestStore store = WriteTestStore(dir, {16, 8}, 2, 4);
  const std::string blocked = (dir / "a_file").string();
  WriteBytes(blocked, "x", 1);
  try {
    ExportHints(HintStoreReader(store.path), blocked);
    ADD_FAILURE() << "no OutputError";
  } catch (const OutputError& error) {
    EXPECT_NE(std::string(error.what()).find(blocked), std::string::npos) << error.what();
  }
}

// A store whose sequence would lead out of the folder export writes to (a crafted
// /index/sequence), or that lists one image twice, is refused before any file is written.
TEST(NpyExportTest, RefusesSequencesThatLeaveTheFolderAndRepeatedImages) {
  const auto dir = MakeScratchDir("npy_escape");
  const std::filesystem::path outside = dir / "outside";
  for (const std::string& sequence :
       {std::string("../../esc"), outside.string(), std::string("a/../../b"), std::string("")}) {
    const std::filesystem::path case_dir = MakeScratchDir("npy_escape_case");
    StoreAttributes attributes = TestAttributes(16, 8);
    std::vector<ImageRecord> records = {TestRecord(0), TestRecord(1)};
    records[1].id.sequence = sequence;
    const std::string path = (case_dir / "hints.h5").string();
    WriteAllDoneStore(path, attributes, records, 5);
    const std::filesystem::path out = case_dir / "ex" / "deep" / "t";
    try {
      ExportHints(HintStoreReader(path), out.string());
      ADD_FAILURE() << "no StoreError for sequence '" << sequence << "'";
    } catch (const StoreError& error) {
      EXPECT_NE(std::string(error.what()).find("row 1: its sequence"), std::string::npos)
          << error.what();
    }
    EXPECT_FALSE(std::filesystem::exists(case_dir / "ex")) << sequence;
    EXPECT_FALSE(std::filesystem::exists(case_dir / "esc")) << sequence;
    EXPECT_FALSE(std::filesystem::exists(outside)) << sequence;
  }

  StoreAttributes attributes = TestAttributes(16, 8);
  std::vector<ImageRecord> records = {TestRecord(0), TestRecord(1), TestRecord(0)};
  const std::string path = (dir / "twice.h5").string();
  WriteAllDoneStore(path, attributes, records, 6);
  try {
    ExportHints(HintStoreReader(path), (dir / "twice").string());
    ADD_FAILURE() << "no StoreError for a repeated image";
  } catch (const StoreError& error) {
    EXPECT_NE(std::string(error.what()).find("row 2 lists the same image as row 0"),
              std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "twice"));
}

}  // namespace
}  // namespace depth_hints::testing
