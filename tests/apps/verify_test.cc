// `depth-hints verify` on whole stores and on stores damaged the ways they get damaged: cut
// files, edited or removed index entries and chunks, a different split, a killed generate.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_support.h"
#include "store/store_verify.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// Exit statuses of verify (apps/commands.h).
constexpr int kSomeFailed = 3, kIncomplete = 4, kDamaged = 5, kSplitMismatch = 6;
using testing::kSmallJob;
const char kSequence[] = "2000_01_01/2000_01_01_drive_0001_sync";

// One synthetic sample and its store, made once; each test damages a copy.
class VerifyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(testing::MakeScratchDir("verify_sample"));
    ASSERT_TRUE(testing::MakeSampleTree(*root_, 4));
    std::string output;
    ASSERT_EQ(
        testing::RunDepthHints("generate --kitti-root " + root_->string() + " --split " +
                                   Split().string() + " --out " + Store().string() + kSmallJob,
                               &output),
        0)
        << output;
  }
  static void TearDownTestSuite() { delete root_; }
  static fs::path Split() { return *root_ / "split.txt"; }
  static fs::path Store() { return *root_ / "hints.h5"; }

  void SetUp() override {
    dir_ = testing::MakeScratchDir("verify");
    copy_ = dir_ / "hints.h5";
    fs::copy_file(Store(), copy_);
  }

  int Verify(const std::string& args) {
    return testing::RunDepthHints("verify --quiet " + args, &output_);
  }

  // Runs Python (h5py as f, numpy as np) on the copy.
  void EditCopy(const std::string& code, const fs::path& store = {}) {
    const fs::path script = dir_ / "edit.py";
    std::ofstream(script) << "import h5py, numpy as np\nf = h5py.File('"
                          << (store.empty() ? copy_ : store).string() << "', 'r+')\n"
                          << code << "\nf.close()\n";
    std::string output;
    ASSERT_EQ(testing::RunShell(testing::SystemPython() + " " + script.string(), &output), 0)
        << output;
  }

  // Python that makes the store one of schema 3, without the digests of schema 4, so that the
  // strings an edit changes are checked one by one rather than refused as a whole.
  static constexpr char kUnseal[] =
      "for name in ('text_sha256', 'text_storage_sha256'): del f['index/sequence'].attrs[name]\n"
      "del f.attrs['attributes_sha256']; f.attrs['schema_version'] = np.int32(3)\n";

  static fs::path* root_;
  fs::path dir_, copy_;
  std::string output_;
};
fs::path* VerifyTest::root_ = nullptr;

TEST_F(VerifyTest, AWholeStoreAndItsOwnSplitAreWhole) {
  EXPECT_EQ(Verify(copy_.string() + " --split " + Split().string()), 0) << output_;
  EXPECT_NE(output_.find(": whole: 8 images (8 done, 0 failed, 0 pending)"), std::string::npos)
      << output_;
}

TEST_F(VerifyTest, ACutFileIsDamaged) {
  fs::resize_file(copy_, fs::file_size(copy_) * 2 / 3);
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  EXPECT_NE(output_.find("truncated file"), std::string::npos) << output_;
}

TEST_F(VerifyTest, ACorruptChunkNamesItsImage) {
  // Overwrite the middle of row 5's disparity chunk in the file.
  const fs::path info = dir_ / "chunk.txt";
  EditCopy("c = f['hints/disparity'].id.get_chunk_info_by_coord((5, 0, 0))\nopen('" +
           info.string() + "', 'w').write('%d %d' % (c.byte_offset, c.size))");
  std::ifstream in(info);
  long offset = 0, size = 0;
  in >> offset >> size;
  ASSERT_GT(size, 64);
  std::fstream file(copy_, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(offset + size / 2);
  file.write("\x13\x37\xde\xad\xbe\xef\x00\xff", 8);
  file.close();
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  EXPECT_NE(output_.find(std::string(kSequence) + " 2 r: row 5: its chunk of /hints/disparity "
                                                  "cannot be read"),
            std::string::npos)
      << output_;
}

TEST_F(VerifyTest, AnIndexThatDisagreesWithTheDataNamesEachImage) {
  EditCopy(
      "f['index/coverage'][1] = 0.25\n"
      "f['index/status'][6] = 7\n"
      "s = f['hints/setting'][2]; d = f['hints/disparity'][2]\n"
      "ys, xs = np.nonzero(d == 0); s[ys[:3], xs[:3]] = 1; f['hints/setting'][2] = s");
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  for (const std::string& expected : std::vector<std::string>{
           std::string(kSequence) + " 0 r: row 1: the index says coverage 0.250000",
           std::string(kSequence) + " 3 l: row 6: index status is 7",
           std::string(kSequence) + " 1 l: row 2: 3 pixels have no disparity but a setting"}) {
    EXPECT_NE(output_.find(expected), std::string::npos) << expected << " in\n" << output_;
  }
  EXPECT_NE(output_.find("DAMAGED"), std::string::npos) << output_;
}

TEST_F(VerifyTest, AMissingChunkOrAMissingAttributeIsDamage) {
  // Rebuild /hints/setting with the same layout but without row 3's chunk.
  EditCopy(
      "old = f['hints/setting']; data = old[:]; chunks = old.chunks\n"
      "del f['hints/setting']\n"
      "new = f['hints'].create_dataset('setting', shape=data.shape, dtype=data.dtype, "
      "chunks=chunks, shuffle=True, compression='gzip', fillvalue=255)\n"
      "for r in range(data.shape[0]):\n"
      "    if r != 3: new[r] = data[r]\n"
      "del f.attrs['created_utc']");
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  EXPECT_NE(output_.find(std::string(kSequence) +
                         " 1 r: row 3: marked done, but /hints/setting has no chunk for it"),
            std::string::npos)
      << output_;
  EXPECT_NE(output_.find("'created_utc' is missing"), std::string::npos) << output_;
}

// Names that would leave the folder export writes to, and two rows of one image: damage that
// verify names row by row, and export refuses before it writes anything.
TEST_F(VerifyTest, NamesThatLeaveTheFolderOrRepeatAreDamageExportRefuses) {
  const fs::path outside = dir_ / "outside";
  EditCopy(std::string(kUnseal) +
           "s = f['index/sequence']\n"
           "s[1] = '../../esc'\n"
           "s[2] = '" +
           outside.string() +
           "'\n"
           "s[5] = s[4]; f['index/frame'][5] = f['index/frame'][4]; "
           "f['index/side'][5] = f['index/side'][4]");
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  for (const std::string& expected :
       {std::string("row 1: its sequence '../../esc' cannot be a folder name: it has a '..' "
                    "path part"),
        "row 2: its sequence '" + outside.string() +
            "' cannot be a folder name: it is an "
            "absolute path",
        std::string("row 5 lists the same image as row 4")}) {
    EXPECT_NE(output_.find(expected), std::string::npos) << expected << " in\n" << output_;
  }
  const fs::path export_dir = dir_ / "ex" / "deep" / "t";
  EXPECT_EQ(
      testing::RunDepthHints("export " + copy_.string() + " " + export_dir.string(), &output_), 1)
      << output_;
  EXPECT_NE(output_.find("row 1: its sequence '../../esc' cannot be a folder name"),
            std::string::npos)
      << output_;
  EXPECT_FALSE(fs::exists(dir_ / "ex" / "esc")) << output_;
  EXPECT_FALSE(fs::exists(outside)) << output_;
  EXPECT_FALSE(fs::exists(export_dir)) << "export wrote before refusing: " << output_;
}

// Per-row calibration is checked as the float32 it is stored as.
TEST_F(VerifyTest, ACalibrationThatCannotBeUsedIsDamage) {
  EditCopy(
      "f['index/fx'][1] = -1\n"
      "f['index/fx'][2] = np.nan; f['index/baseline'][2] = 0.5\n"
      "f['index/doffs'][3] = np.inf; f['index/fx'][3] = 700; f['index/baseline'][3] = 0.5");
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  for (const char* expected :
       {"row 1: its calibration (fx -1", "row 2: its calibration (fx nan",
        "row 3: its calibration (fx 700, baseline 0.5, doffs inf) cannot be used: doffs"}) {
    EXPECT_NE(output_.find(expected), std::string::npos) << expected << " in\n" << output_;
  }
}

// An external link in place of /hints/disparity is not followed: the store is damaged.
TEST_F(VerifyTest, AnExternalLinkInPlaceOfTheHintsIsDamage) {
  const fs::path other = dir_ / "other.h5";
  fs::copy_file(copy_, other);
  EditCopy(
      "del f['hints/disparity']\n"
      "f['hints/disparity'] = h5py.ExternalLink('" +
      other.string() + "', '/hints/disparity')");
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  EXPECT_NE(output_.find("'disparity' is an external link, not a dataset of the file itself"),
            std::string::npos)
      << output_;
  EXPECT_EQ(
      testing::RunDepthHints("export " + copy_.string() + " " + (dir_ / "ex").string(), &output_),
      1)
      << output_;
  EXPECT_NE(output_.find("external link"), std::string::npos) << output_;
}

// A done row whose chunk is gone is refused by export (and every reader), not read as zeros.
TEST_F(VerifyTest, ExportRefusesADoneRowWithoutItsChunk) {
  EditCopy(
      "old = f['hints/disparity']; data = old[:]; chunks = old.chunks\n"
      "del f['hints/disparity']\n"
      "new = f['hints'].create_dataset('disparity', shape=data.shape, dtype=data.dtype, "
      "chunks=chunks, shuffle=True, compression='gzip')\n"
      "for r in range(data.shape[0]):\n"
      "    if r != 2: new[r] = data[r]");
  EXPECT_EQ(
      testing::RunDepthHints("export " + copy_.string() + " " + (dir_ / "ex").string(), &output_),
      1)
      << output_;
  EXPECT_NE(output_.find("(row 2) is marked done, but /hints/disparity has no chunk"),
            std::string::npos)
      << output_;
}

// Sizes read from a store are checked against what the file can hold before anything is
// allocated: a 100000x100000 hint size, a 50M-row index with no data behind it.
TEST_F(VerifyTest, SizesTheFileCannotHoldAreRefusedBeforeAllocating) {
  const fs::path huge = dir_ / "huge.h5";
  fs::copy_file(copy_, huge);
  EditCopy("f.attrs['width'] = np.int32(100000); f.attrs['height'] = np.int32(100000)", huge);
  EXPECT_EQ(Verify(huge.string()), kDamaged) << output_;
  EXPECT_NE(output_.find("hint size 100000x100000"), std::string::npos) << output_;
  for (const char* command : {"inspect ", "export ", "picture --out x.png "}) {
    EXPECT_EQ(testing::RunDepthHints(std::string(command) + huge.string() +
                                         (command[0] == 'e' ? " " + (dir_ / "ex").string() : ""),
                                     &output_),
              1)
        << command << output_;
    EXPECT_NE(output_.find("its hint size 100000x100000 is beyond"), std::string::npos)
        << command << output_;
  }

  EditCopy(
      "rows = 50_000_000\n"
      "for name in list(f['index']):\n"
      "    dtype = f['index'][name].dtype\n"
      "    del f['index'][name]\n"
      "    f['index'].create_dataset(name, shape=(rows,), dtype=dtype)\n"
      "for name in ('disparity', 'setting'):\n"
      "    old = f['hints'][name]; dtype, chunks = old.dtype, old.chunks\n"
      "    del f['hints'][name]\n"
      "    f['hints'].create_dataset(name, shape=(rows,) + chunks[1:], dtype=dtype, "
      "chunks=chunks)");
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  EXPECT_NE(output_.find("declares 50000000 entries"), std::string::npos) << output_;
  EXPECT_EQ(testing::RunDepthHints("inspect " + copy_.string(), &output_), 1) << output_;
  EXPECT_NE(output_.find("declares 50000000 entries"), std::string::npos) << output_;
}

// A store with no rows (generate never writes one; h5py can; here also marked as the only shard
// of a split of no rows, for merge): verify says it is damaged and every command that reads a
// store refuses it with the same one sentence naming the file.
TEST_F(VerifyTest, AStoreOfNoRowsIsNamedByEveryCommandThatReadsOne) {
  EditCopy(
      "for name in list(f['index']):\n"
      "    dtype = f['index'][name].dtype\n"
      "    del f['index'][name]\n"
      "    f['index'].create_dataset(name, shape=(0,), dtype=dtype)\n"
      "for name in ('disparity', 'setting'):\n"
      "    old = f['hints'][name]; dtype, chunks = old.dtype, old.chunks\n"
      "    del f['hints'][name]\n"
      "    f['hints'].create_dataset(name, shape=(0,) + chunks[1:], dtype=dtype, chunks=chunks,\n"
      "                              maxshape=(None,) + chunks[1:])\n"
      "f.attrs['shard_index'] = np.int32(0); f.attrs['shard_count'] = np.int32(1)\n"
      "f.attrs['shard_first_row'] = np.int32(0); f.attrs['split_rows'] = np.int32(0)");
  const std::string message = copy_.string() + ": bad hint store: it holds no images";
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  EXPECT_NE(output_.find("bad hint store: it holds no images"), std::string::npos) << output_;
  const std::string store = " " + copy_.string();
  for (const std::string& command :
       {"inspect --quiet" + store, "inspect --quiet --json" + store,
        "inspect --quiet" + store + " --pictures " + (dir_ / "pictures").string(),
        "export --format npy" + store + " " + (dir_ / "npy").string(), "evaluate --quiet" + store,
        "evaluate --quiet --confidence" + store,
        "picture" + store + " --image '" + std::string(kSequence) + " 0 l' --out " +
            (dir_ / "x.png").string(),
        "merge --out " + (dir_ / "merged.h5").string() + store}) {
    EXPECT_EQ(testing::RunDepthHints(command, &output_), 1) << command << "\n" << output_;
    EXPECT_NE(output_.find(message), std::string::npos) << command << "\n" << output_;
  }
  EXPECT_FALSE(fs::exists(dir_ / "npy")) << "export made its folder for nothing";
  EXPECT_FALSE(fs::exists(dir_ / "merged.h5"));
}

// Findings 7 and 13 of issue 25: a one-bit flip of the camera's fx (exported depths 1.35 % off)
// or of an index frame (a hint exported under another frame) passed verify and every reader.
TEST_F(VerifyTest, EveryCommandThatReadsAStoreRefusesAFlippedAttributeOrIndexBit) {
  const std::string flip_fx =
      "a = np.array(f.attrs['fx'], dtype='<f4').view('<u4') ^ np.uint32(1 << 17)\n"
      "f.attrs.modify('fx', a.view('<f4'))";
  // Bit 0 of row 1's frame, in the file's bytes (HDF5 would recompute the checksum).
  const std::string flip_frame =
      "offset = f['index/frame'].id.get_chunk_info(0).byte_offset + 4\n"
      "f.close()\n"
      "with open('" +
      copy_.string() +
      "', 'r+b') as raw:\n"
      "    raw.seek(offset); byte = raw.read(1)[0]\n"
      "    raw.seek(offset); raw.write(bytes([byte ^ 1]))\n"
      "f = h5py.File('" +
      copy_.string() + "', 'r')";
  for (const auto& [edit, refusal] :
       {std::pair{flip_fx, std::string(": bad hint store: its camera fx is")},
        std::pair{flip_frame, std::string(": cannot read the index")}}) {
    fs::copy_file(Store(), copy_, fs::copy_options::overwrite_existing);
    EditCopy(edit);
    EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
    const std::string store = " " + copy_.string();
    for (const std::string& command :
         {"inspect --quiet" + store, "export --format npy" + store + " " + (dir_ / "npy").string(),
          "evaluate --quiet" + store,
          "picture" + store + " --image '" + std::string(kSequence) + " 0 l' --out " +
              (dir_ / "x.png").string()}) {
      EXPECT_EQ(testing::RunDepthHints(command, &output_), 1) << command << "\n" << output_;
      EXPECT_NE(output_.find(copy_.string() + refusal), std::string::npos) << command << output_;
    }
    EXPECT_FALSE(fs::exists(dir_ / "npy")) << "export wrote from a damaged store";
  }
}

TEST_F(VerifyTest, AFileThatIsNotAStoreIsDamaged) {
  EditCopy("del f.attrs['schema_version']");
  EXPECT_EQ(Verify(copy_.string()), kDamaged) << output_;
  EXPECT_NE(output_.find("not a hint store"), std::string::npos) << output_;
  EXPECT_NE(output_.find("its index was not read"), std::string::npos) << output_;
}

TEST_F(VerifyTest, AnotherSplitOrOrderDoesNotMatch) {
  const fs::path reordered = dir_ / "reordered.txt";
  std::ofstream(reordered) << kSequence << " 0 r\n"
                           << kSequence << " 0 l\n"
                           << kSequence << " 1 l\n"
                           << kSequence << " 1 r\n"
                           << kSequence << " 2 l\n"
                           << kSequence << " 2 r\n"
                           << kSequence << " 3 l\n"
                           << kSequence << " 9 l\n";
  EXPECT_EQ(Verify(copy_.string() + " --split " + reordered.string()), kSplitMismatch) << output_;
  for (const std::string& expected : std::vector<std::string>{
           std::string("differs from the one the store was made from"),
           "line 1 of " + reordered.string() + " is row 1 of the store, not row 0",
           std::string(kSequence) + " 9 l: line 8 of " + reordered.string() +
               " is not in the store",
           std::string(kSequence) + " 3 r: row 7 is not a line of " + reordered.string()}) {
    EXPECT_NE(output_.find(expected), std::string::npos) << expected << " in\n" << output_;
  }
}

TEST_F(VerifyTest, FailedImagesAreListedWithTheirReason) {
  EditCopy(std::string(kUnseal) +
           "f['index/status'][4] = 2\nf['index/error'][4] = 'image_02/x.png: missing'");
  EXPECT_EQ(Verify(copy_.string()), kSomeFailed) << output_;
  EXPECT_NE(output_.find(std::string(kSequence) + " 2 l: failed: image_02/x.png: missing"),
            std::string::npos)
      << output_;
}

TEST_F(VerifyTest, APartialStoreWithPendingRowsIsIncomplete) {
  const fs::path partial = dir_ / "other.h5.partial";
  fs::rename(copy_, partial);
  EditCopy("f['index/status'][5:] = 0", partial);
  // Named by the store it is to become, or as itself.
  for (const fs::path& named : {dir_ / "other.h5", partial}) {
    EXPECT_EQ(Verify(named.string()), kIncomplete) << output_;
    EXPECT_NE(output_.find("is the unfinished output of generate"), std::string::npos) << output_;
    EXPECT_NE(output_.find("3 of 8 images are pending (never generated), the first row 5 (" +
                           std::string(kSequence) + " 2 r)"),
              std::string::npos)
        << output_;
    EXPECT_NE(output_.find("INCOMPLETE: 8 images (5 done, 0 failed, 3 pending)"), std::string::npos)
        << output_;
  }
}

TEST_F(VerifyTest, WhatAKilledGenerateLeftIsIncomplete) {
  // 80 images with the reference's 12 settings on one thread: long enough to be killed mid-run.
  const fs::path root = dir_ / "long";
  ASSERT_EQ(testing::RunDepthHints(
                "sample --width 320 --height 100 --frames 40 --out " + root.string(), &output_),
            0)
      << output_;
  const fs::path store = dir_ / "killed.h5";
  const std::string script =
      testing::DepthHintsBinary() + " generate --threads 1 --kitti-root " + root.string() +
      " --split " + (root / "split.txt").string() + " --out " + store.string() +
      " --quiet --size 256x80 & pid=$!; for i in $(seq 400); do if [ -s " + store.string() +
      ".journal ] || [ -s " + store.string() +
      ".partial ]; then break; fi; sleep 0.05; done; sleep 0.3; kill -9 $pid; "
      "wait $pid; echo exit=$?";
  ASSERT_EQ(testing::RunShell(script, &output_), 0) << output_;
  ASSERT_NE(output_.find("exit=137"), std::string::npos) << "not killed: " << output_;
  ASSERT_FALSE(fs::exists(store)) << "generate finished before it was killed";

  EXPECT_EQ(Verify(store.string()), kIncomplete) << output_;
  EXPECT_NE(output_.find("INCOMPLETE"), std::string::npos) << output_;
  EXPECT_NE(output_.find("did not finish"), std::string::npos) << output_;

  // The library says the same: incomplete, not damaged, and nothing else.
  const StoreVerification result = VerifyStore(store.string(), "");
  EXPECT_EQ(result.health(), StoreHealth::kIncomplete);
  for (const StoreFinding& finding : result.findings) {
    EXPECT_EQ(finding.health, StoreHealth::kIncomplete) << finding.message;
  }
}

TEST_F(VerifyTest, NoStoreAtAllIsAnErrorNamingThePath) {
  EXPECT_EQ(Verify((dir_ / "absent.h5").string()), 1) << output_;
  EXPECT_NE(output_.find("no hint store at " + (dir_ / "absent.h5").string()), std::string::npos)
      << output_;
  EXPECT_EQ(Verify(copy_.string() + " --split " + (dir_ / "absent.txt").string()), 1) << output_;
  EXPECT_NE(output_.find("absent.txt"), std::string::npos) << output_;
}

}  // namespace
}  // namespace depth_hints
