// The store's integrity model (docs/store-format.md, "Integrity") and the reader checks every
// reader shares (store_open.h): damage of every kind is refused with one message naming the file.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/resource.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <random>

#include "store/hint_encoding.h"
#include "store/hint_store_reader.h"
#include "store/hint_store_writer.h"
#include "store/store_attributes.h"
#include "store/store_merge.h"
#include "store/store_verify.h"
#include "store_damage.h"
#include "store_test_data.h"

namespace depth_hints::testing {
namespace {

namespace fs = std::filesystem;

// A store of `rows` done rows of random hints at 256x64 (fx 148.48), written with `codec`; with
// `confidence`, /hints/confidence too and a last row that failed.
std::string WriteDoneStore(const fs::path& dir, const std::string& name, StoreCodec codec,
                           size_t rows = 3, unsigned seed = 5, bool confidence = false) {
  const std::string path = (dir / name).string();
  StoreAttributes attributes = TestAttributes(256, 64);
  attributes.codec = codec;
  if (confidence) attributes.confidence_scale = "test: 255 = sure";
  std::vector<ImageRecord> records;
  for (size_t row = 0; row < rows; ++row) records.push_back(TestRecord(row));
  HintStoreWriter writer(path, attributes, records);
  std::mt19937 rng(seed);
  for (size_t row = 0; row < rows; ++row) {
    if (confidence && row + 1 == rows) {
      records[row].status = ImageStatus::kFailed;
      records[row].error = "cannot read image_02/0000000011.png: no such file";
      writer.WriteFailure(row, records[row]);
      continue;
    }
    FusedHint hint = RealisticHint(rng, {256, 64});
    if (confidence) hint.confidence = cv::Mat(hint.disparity > 0) / 255 * 200;
    records[row].status = ImageStatus::kDone;
    records[row].coverage = Coverage(hint);
    writer.WriteHint(row, EncodeHint(hint, kDefaultDeflateLevel, codec), records[row]);
  }
  writer.Close();
  return path;
}

// Every row's hint as the reader returns it, with the index entries, as one comparable text.
std::string EverythingRead(const std::string& path) {
  const HintStoreReader reader(path);
  std::string all;
  for (size_t row = 0; row < reader.size(); ++row) {
    const ImageRecord& record = reader.record(row);
    all += ToString(record.id) + record.image_path + std::to_string(record.coverage) +
           std::to_string(record.source_width) + std::to_string(record.source_height);
    if (record.calibration) {
      all += std::to_string(record.calibration->fx) + std::to_string(record.calibration->baseline) +
             std::to_string(record.calibration->doffs);
    }
    if (record.status != ImageStatus::kDone) continue;
    const FusedHint hint = reader.ReadHint(row);
    all.append(hint.disparity.ptr<char>(), hint.disparity.total() * hint.disparity.elemSize());
    all.append(hint.setting.ptr<char>(), hint.setting.total());
    if (reader.HasConfidence()) all.append(hint.confidence.ptr<char>(), hint.confidence.total());
    const cv::Mat depth = reader.ReadDepth(row);
    all.append(depth.ptr<char>(), depth.total() * depth.elemSize());
  }
  return all;
}

TEST(StoreIntegrity, Fletcher32IsHdf5sChecksum) {
  const fs::path dir = MakeScratchDir("fletcher32");
  std::mt19937 rng(3);
  for (const size_t size : {1u, 2u, 3u, 719u, 720u, 721u, 5001u, 65536u}) {
    std::vector<uint8_t> data(size);
    for (uint8_t& byte : data) byte = static_cast<uint8_t>(rng() % 3 == 0 ? 0xff : rng());
    const std::string path = (dir / ("f" + std::to_string(size) + ".h5")).string();
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims = size;
    const hid_t space = H5Screate_simple(1, &dims, nullptr);
    const hid_t properties = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(properties, 1, &dims);
    H5Pset_fletcher32(properties);
    const hid_t dataset =
        H5Dcreate2(file, "x", H5T_STD_U8LE, space, H5P_DEFAULT, properties, H5P_DEFAULT);
    ASSERT_GE(H5Dwrite(dataset, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
    const hsize_t origin = 0;
    hsize_t stored = 0;
    H5Dget_chunk_storage_size(dataset, &origin, &stored);
    ASSERT_EQ(stored, size + 4);
    std::vector<uint8_t> chunk(stored);
    uint32_t mask = 0;
    H5Dread_chunk(dataset, H5P_DEFAULT, &origin, &mask, chunk.data());
    H5Dclose(dataset);
    H5Pclose(properties);
    H5Sclose(space);
    H5Fclose(file);
    const uint32_t ours = Fletcher32(data.data(), size);
    const uint32_t theirs = chunk[size] | chunk[size + 1] << 8 | chunk[size + 2] << 16 |
                            static_cast<uint32_t>(chunk[size + 3]) << 24;
    EXPECT_EQ(ours, theirs) << size << " bytes";
  }
}

// Finding 9: a flipped bit in an SZIP chunk used to decode to other disparities, unnoticed.
TEST(StoreIntegrity, EveryBitFlipInAnSzipChunkIsRefused) {
  const fs::path dir = MakeScratchDir("szip_flips");
  const std::string path = WriteDoneStore(dir, "szip.h5", StoreCodec::kSzip);
  const std::vector<StoredBytes> chunks = StoredBytesOf(path, "/hints/disparity");
  ASSERT_EQ(chunks.size(), 3u);
  std::mt19937 rng(9);
  int read_silently = 0;
  for (int flip = 0; flip < 40; ++flip) {
    const size_t row = flip % chunks.size();
    const uint64_t offset = chunks[row].offset + rng() % chunks[row].size;
    const int bit = static_cast<int>(rng() % 8);
    FlipFileBit(path, offset, bit);
    try {
      HintStoreReader(path).ReadHint(row);
      ++read_silently;
    } catch (const StoreError& error) {
      EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
    }
    FlipFileBit(path, offset, bit);
  }
  EXPECT_EQ(read_silently, 0) << "of 40 flips";
  EXPECT_NO_THROW(EverythingRead(path));
}

// Finding 13: the index columns had no checksum; a flipped bit of a `frame` moved a hint to
// another frame.
TEST(StoreIntegrity, EveryBitFlipOfAnIndexFrameIsRefused) {
  const fs::path dir = MakeScratchDir("frame_flips");
  const std::string path = WriteDoneStore(dir, "deflate.h5", StoreCodec::kDeflate);
  const std::vector<StoredBytes> frames = StoredBytesOf(path, "/index/frame");
  ASSERT_FALSE(frames.empty());
  for (int bit = 0; bit < 32; ++bit) {
    const uint64_t offset = frames[0].offset + 4 + bit / 8;  // row 1's frame
    FlipFileBit(path, offset, bit % 8);
    const std::string message = StoreErrorMessage([&] { HintStoreReader{path}; });
    EXPECT_NE(message.find(path), std::string::npos) << bit << ": " << message;
    const StoreVerification verification = VerifyStore(path, "");
    EXPECT_EQ(verification.health(), StoreHealth::kDamaged) << bit;
    FlipFileBit(path, offset, bit % 8);
  }
  EXPECT_NO_THROW(EverythingRead(path));
}

// Finding 7: fx 148.48 -> 150.48 (one bit) gave depths 1.35 % off; NaN, negative, 0 and inf
// reached every reader.
TEST(StoreIntegrity, AChangedCameraIsRefusedWithOrWithoutTheDigest) {
  const fs::path dir = MakeScratchDir("camera");
  const std::string sealed = WriteDoneStore(dir, "sealed.h5", StoreCodec::kDeflate);
  FlipAttributeBit(sealed, "fx", 17);
  std::string message = StoreErrorMessage([&] { HintStoreReader{sealed}; });
  EXPECT_NE(message.find(sealed + ": bad hint store: its camera fx is 150.48"), std::string::npos)
      << message;
  EXPECT_EQ(VerifyStore(sealed, "").health(), StoreHealth::kDamaged);

  const float values[] = {std::numeric_limits<float>::quiet_NaN(), -148.48f, 0.f,
                          std::numeric_limits<float>::infinity()};
  for (const char* name : {"fx", "baseline", "cy"}) {
    for (const float value : values) {
      const std::string old = WriteDoneStore(dir, "old.h5", StoreCodec::kDeflate, 1);
      MakeUnsealedSchema3(old);
      EXPECT_NO_THROW(HintStoreReader{old});
      SetFloatAttribute(old, name, value);
      message = StoreErrorMessage([&] { HintStoreReader{old}; });
      EXPECT_NE(message.find(old + ": bad hint store: its camera " + name), std::string::npos)
          << message;
    }
  }
}

TEST(StoreIntegrity, TheAttributeDigestSealsEveryRootAttribute) {
  const fs::path dir = MakeScratchDir("digest");
  const std::string path = WriteDoneStore(dir, "store.h5", StoreCodec::kDeflate);
  const std::string before = EverythingRead(path);
  FlipAttributeBit(path, "tool_version", 3);
  std::string message = StoreErrorMessage([&] { HintStoreReader{path}; });
  EXPECT_NE(message.find(path + ": damaged store: its root attributes do not match their SHA-256 "
                                "'attributes_sha256'"),
            std::string::npos)
      << message;
  FlipAttributeBit(path, "tool_version", 3);
  EXPECT_EQ(EverythingRead(path), before);

  // A schema 4 store without its digest is damaged; a schema 3 store (made before it) reads.
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Adelete(file, "attributes_sha256");
  H5Fclose(file);
  message = StoreErrorMessage([&] { HintStoreReader{path}; });
  EXPECT_NE(message.find("its root attribute 'attributes_sha256' is missing"), std::string::npos)
      << message;
  MakeUnsealedSchema3(path);
  EXPECT_EQ(EverythingRead(path), before);
}

// Finding 11: float32 or int32 hint datasets were converted or clamped silently.
TEST(StoreIntegrity, HintAndIndexDatasetsOfAnotherTypeAreRefused) {
  const fs::path dir = MakeScratchDir("dtypes");
  struct Case {
    const char* dataset;
    hid_t file_type, memory_type;
    size_t element_size;
    const char* expected;
  };
  for (const Case& edit : {Case{"/hints/disparity", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, 4,
                                "/hints/disparity must be [N,64,256] of int16"},
                           Case{"/hints/disparity", H5T_STD_I32LE, H5T_NATIVE_INT32, 4,
                                "/hints/disparity must be [N,64,256] of int16"},
                           Case{"/hints/setting", H5T_STD_I16LE, H5T_NATIVE_INT16, 2,
                                "/hints/setting must be [N,64,256] of uint8"},
                           Case{"/index/frame", H5T_STD_I64LE, H5T_NATIVE_INT64, 8,
                                "/index/frame is not of type int32"},
                           Case{"/index/fx", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8,
                                "/index/fx is not of type float32"}}) {
    const std::string path = WriteDoneStore(dir, "store.h5", StoreCodec::kDeflate);
    ReplaceDataset(path, edit.dataset, edit.file_type, edit.memory_type, edit.element_size);
    const std::string message = StoreErrorMessage([&] { HintStoreReader{path}; });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(edit.expected), std::string::npos) << edit.dataset << ": " << message;
    EXPECT_EQ(VerifyStore(path, "").health(), StoreHealth::kDamaged) << edit.dataset;
  }
}

// Finding 12: /hints or /index as a soft or external link to a group was followed.
TEST(StoreIntegrity, GroupsThatAreLinksAreRefused) {
  const fs::path dir = MakeScratchDir("group_links");
  for (const char* group : {"hints", "index"}) {
    for (const bool external : {false, true}) {
      const std::string path = WriteDoneStore(dir, "store.h5", StoreCodec::kDeflate);
      const std::string other = WriteDoneStore(dir, "other.h5", StoreCodec::kDeflate);
      const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      const std::string moved = std::string("/elsewhere_") + group;
      H5Lmove(file, group, file, moved.c_str(), H5P_DEFAULT, H5P_DEFAULT);
      if (external) {
        H5Lcreate_external(other.c_str(), group, file, group, H5P_DEFAULT, H5P_DEFAULT);
      } else {
        H5Lcreate_soft(moved.c_str(), file, group, H5P_DEFAULT, H5P_DEFAULT);
      }
      H5Fclose(file);
      const std::string message = StoreErrorMessage([&] { HintStoreReader{path}; });
      EXPECT_NE(message.find(path + ": not a hint store: /" + group + " is " +
                             (external ? "an external" : "a soft") + " link"),
                std::string::npos)
          << message;
      EXPECT_EQ(VerifyStore(path, "").health(), StoreHealth::kDamaged) << group;
    }
  }
}

// Finding 16: a small store declaring millions of rows made readers allocate gigabytes.
TEST(StoreIntegrity, MoreRowsThanTheCapAreRefusedBeforeAllocating) {
  const fs::path dir = MakeScratchDir("row_cap");
  const std::string path = WriteDoneStore(dir, "store.h5", StoreCodec::kDeflate);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  for (const char* name : {"/hints/disparity", "/hints/setting"}) {
    const hid_t old = H5Dopen2(file, name, H5P_DEFAULT);
    const hid_t type = H5Dget_type(old);
    const hid_t properties = H5Dget_create_plist(old);
    H5Dclose(old);
    H5Ldelete(file, name, H5P_DEFAULT);
    const hsize_t dims[3] = {kMaxStoreRows + 1, 64, 256};
    const hid_t space = H5Screate_simple(3, dims, nullptr);
    H5Dclose(H5Dcreate2(file, name, type, space, H5P_DEFAULT, properties, H5P_DEFAULT));
    H5Sclose(space);
    H5Pclose(properties);
    H5Tclose(type);
  }
  H5Fclose(file);
  EXPECT_LT(fs::file_size(path), 1u << 20);
  const std::string message = StoreErrorMessage([&] { HintStoreReader{path}; });
  EXPECT_NE(message.find(path + ": bad hint store: /hints/disparity declares 1000001 entries, more "
                                "than the 1000000 rows a store may have"),
            std::string::npos)
      << message;
  EXPECT_THROW(HintStoreWriter(path, TestAttributes(8, 8),
                               std::vector<ImageRecord>(kMaxStoreRows + 1, TestRecord(0))),
               StoreError);
}

// Two shard stores of 3 done rows each at 256x64, in `dir`; their hints in `hints`.
std::vector<std::string> WriteShards(const fs::path& dir, size_t count,
                                     std::vector<FusedHint>* hints, StoreCodec codec) {
  std::vector<std::string> paths;
  std::mt19937 rng(21);
  StoreAttributes attributes = TestAttributes(256, 64);
  attributes.codec = codec;
  for (size_t shard = 0; shard < count; ++shard) {
    const std::string path = (dir / ("h.shard-" + std::to_string(shard) + ".h5")).string();
    std::vector<ImageRecord> records;
    for (size_t row = 0; row < 3; ++row) records.push_back(TestRecord(shard * 3 + row));
    HintStoreWriter writer(
        path, attributes, records,
        ShardPlacement{static_cast<int>(shard), static_cast<int>(count), shard * 3, count * 3});
    for (size_t row = 0; row < 3; ++row) {
      hints->push_back(RealisticHint(rng, {256, 64}));
      records[row].status = ImageStatus::kDone;
      records[row].coverage = Coverage(hints->back());
      writer.WriteHint(row, EncodeHint(hints->back(), kDefaultDeflateLevel, codec), records[row]);
    }
    writer.Close();
    paths.push_back(path);
  }
  return paths;
}

// Finding 8: a shard put through h5repack (another filter pipeline) was copied chunk by chunk
// into a garbage merged store, exit 0.
TEST(StoreIntegrity, MergeDecodesAShardStoredWithAnotherPipeline) {
  for (const StoreCodec codec : {StoreCodec::kDeflate, StoreCodec::kSzip}) {
    const fs::path dir = MakeScratchDir(std::string("merge_repacked_") + NameOf(codec));
    std::vector<FusedHint> hints;
    const std::vector<std::string> shards = WriteShards(dir, 2, &hints, codec);
    ReplaceDataset(shards[1], "/hints/disparity", H5T_STD_I16LE, H5T_NATIVE_INT16, 2, false, 9);
    ReplaceDataset(shards[1], "/hints/setting", H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, false, 1);
    const std::string merged = (dir / "merged.h5").string();
    const MergeSummary summary = MergeShardStores(shards, merged);
    EXPECT_TRUE(summary.reencoded);
    const HintStoreReader reader(merged);
    ASSERT_EQ(reader.size(), hints.size());
    for (size_t row = 0; row < hints.size(); ++row) {
      const FusedHint read = reader.ReadHint(row);
      EXPECT_EQ(cv::norm(read.disparity, hints[row].disparity, cv::NORM_INF), 0) << row;
      EXPECT_EQ(cv::norm(read.setting, hints[row].setting, cv::NORM_INF), 0) << row;
    }
  }
}

// Finding 23: merge opened every shard at once and ran out of file descriptors.
TEST(StoreIntegrity, MergeOpensOneShardAtATime) {
  const fs::path dir = MakeScratchDir("merge_many");
  std::vector<FusedHint> hints;
  const std::vector<std::string> shards = WriteShards(dir, 40, &hints, StoreCodec::kDeflate);
  size_t open_now = 0;
  for (const auto& entry : fs::directory_iterator("/proc/self/fd")) {
    (void)entry;
    ++open_now;
  }
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &saved), 0);
  rlimit lowered = saved;
  lowered.rlim_cur = open_now + 12;  // room for the output and a few shards, not for 40
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &lowered), 0);
  std::string error;
  try {
    MergeShardStores(shards, (dir / "merged.h5").string());
  } catch (const std::exception& e) {
    error = e.what();
  }
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &saved), 0);
  EXPECT_EQ(error, "");
  EXPECT_EQ(HintStoreReader((dir / "merged.h5").string()).size(), 120u);
}

// What one flipped bit did: the reader refused the store (or a row), returned exactly what it
// returned before, or returned something else (a silently wrong answer).
enum class FlipOutcome { kRefused, kUnchanged, kChanged };

struct Campaign {
  std::string path, before;
  int flips = 0, refused = 0, unchanged = 0;
  std::vector<std::string> silent;     // flips whose changed values reached the reader
  std::vector<std::string> unflagged;  // flips the reader refused but verify called whole

  // Reads everything after `flip` (then undone by `undo`) and records what happened.
  template <typename Flip, typename Undo>
  void Try(const std::string& what, Flip flip, Undo undo) {
    flip();
    ++flips;
    FlipOutcome outcome = FlipOutcome::kUnchanged;
    try {
      outcome = EverythingRead(path) == before ? FlipOutcome::kUnchanged : FlipOutcome::kChanged;
    } catch (const StoreError&) {
      outcome = FlipOutcome::kRefused;
    }
    if (outcome == FlipOutcome::kChanged) silent.push_back(what);
    if (outcome == FlipOutcome::kRefused) {
      ++refused;
      if (VerifyStore(path, "").health() != StoreHealth::kDamaged) unflagged.push_back(what);
    }
    if (outcome == FlipOutcome::kUnchanged) ++unchanged;
    undo();
  }
};

// Item 5 of issue 25: random single-bit flips, seeded, over the stored bytes of every dataset and
// the value of every attribute, for both codecs: no flip reaches a reader as a changed value,
// and verify calls every store damaged that the reader refuses.
TEST(StoreCampaign, EveryBitFlipIsRefusedOrChangesNothingAReaderReturns) {
  const fs::path dir = MakeScratchDir("flip_campaign");
  for (const StoreCodec codec : {StoreCodec::kDeflate, StoreCodec::kSzip}) {
    Campaign campaign;
    campaign.path = WriteDoneStore(dir, std::string(NameOf(codec)) + ".h5", codec, 4, 8,
                                   codec == StoreCodec::kDeflate);
    campaign.before = EverythingRead(campaign.path);
    std::mt19937 rng(codec == StoreCodec::kDeflate ? 11 : 12);
    std::vector<std::string> datasets;
    for (const char* name : {"/hints/disparity", "/hints/setting", "/hints/confidence"}) {
      datasets.push_back(name);
    }
    for (const char* name :
         {"sequence", "frame", "side", "source_width", "source_height", "coverage", "status",
          "error", "fx", "baseline", "doffs", "image_path"}) {
      datasets.push_back(std::string("/index/") + name);
    }
    if (codec == StoreCodec::kSzip) datasets.erase(datasets.begin() + 2);  // no confidence
    for (const std::string& dataset : datasets) {
      const std::vector<StoredBytes> stored = StoredBytesOf(campaign.path, dataset);
      ASSERT_FALSE(stored.empty()) << dataset;
      for (int k = 0; k < 12; ++k) {
        const StoredBytes& chunk = stored[rng() % stored.size()];
        const uint64_t offset = chunk.offset + rng() % chunk.size;
        const int bit = static_cast<int>(rng() % 8);
        const auto flip = [&] { FlipFileBit(campaign.path, offset, bit); };
        campaign.Try(dataset + " byte " + std::to_string(offset), flip, flip);
      }
    }
    for (const std::string& name : RootAttributeNames(campaign.path)) {
      const size_t bits = FlipAttributeBit(campaign.path, name, 0);
      FlipAttributeBit(campaign.path, name, 0);
      for (int k = 0; k < 3; ++k) {
        const size_t bit = rng() % bits;
        const auto flip = [&] { FlipAttributeBit(campaign.path, name, bit); };
        campaign.Try("attribute " + name + " bit " + std::to_string(bit), flip, flip);
      }
    }
    EXPECT_EQ(EverythingRead(campaign.path), campaign.before) << "the flips were not undone";
    EXPECT_TRUE(campaign.silent.empty())
        << NameOf(codec) << ": read as other values: " << ::testing::PrintToString(campaign.silent);
    EXPECT_TRUE(campaign.unflagged.empty())
        << NameOf(codec)
        << ": verify saw no damage: " << ::testing::PrintToString(campaign.unflagged);
    EXPECT_GT(campaign.refused, campaign.flips * 9 / 10) << NameOf(codec);
    std::cout << NameOf(codec) << ": " << campaign.flips << " flips, " << campaign.refused
              << " refused by the reader and verify, " << campaign.unchanged
              << " changed nothing a reader returns\n";
  }
}

}  // namespace
}  // namespace depth_hints::testing
