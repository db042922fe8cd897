#include "store/hint_encoding.h"

#include <fmt/format.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <stdexcept>
#include <thread>

#include "store/hint_store_reader.h"
#include "store/hint_store_writer.h"
#include "store/store_attributes.h"
#include "store_test_data.h"

namespace depth_hints::testing {
namespace {

// Inflates a chunk and undoes the shuffle of `element_size`-byte elements.
std::vector<uint8_t> Decode(const std::vector<uint8_t>& chunk, size_t bytes, size_t element_size) {
  std::vector<uint8_t> shuffled(bytes);
  uLongf size = bytes;
  EXPECT_EQ(uncompress(shuffled.data(), &size, chunk.data(), chunk.size()), Z_OK);
  EXPECT_EQ(size, bytes);
  std::vector<uint8_t> plain(bytes);
  const size_t count = bytes / element_size;
  for (size_t i = 0; i < count; ++i) {
    for (size_t k = 0; k < element_size; ++k) plain[i * element_size + k] = shuffled[k * count + i];
  }
  return plain;
}

TEST(HintEncodingTest, ChunksInflateAndUnshuffleToTheImages) {
  std::mt19937 rng(1);
  const FusedHint hint = RandomHint(rng, {37, 11}, 0.3);
  const EncodedHint encoded = EncodeHint(hint);
  EXPECT_EQ(encoded.size, cv::Size(37, 11));
  const std::vector<uint8_t> disparity = Decode(encoded.disparity_chunk, 37 * 11 * 2, 2);
  const std::vector<uint8_t> setting = Decode(encoded.setting_chunk, 37 * 11, 1);
  EXPECT_EQ(std::memcmp(disparity.data(), hint.disparity.data, disparity.size()), 0);
  EXPECT_EQ(std::memcmp(setting.data(), hint.setting.data, setting.size()), 0);
}

TEST(HintEncodingTest, EncodesAViewOfALargerImage) {
  std::mt19937 rng(2);
  const FusedHint whole = RandomHint(rng, {50, 20}, 0.3);
  const cv::Rect part(5, 3, 30, 12);
  const FusedHint view{whole.disparity(part), whole.setting(part)};
  const FusedHint copy{view.disparity.clone(), view.setting.clone()};
  const EncodedHint from_view = EncodeHint(view);
  const EncodedHint from_copy = EncodeHint(copy);
  EXPECT_EQ(from_view.disparity_chunk, from_copy.disparity_chunk);
  EXPECT_EQ(from_view.setting_chunk, from_copy.setting_chunk);
}

TEST(HintEncodingTest, IsTheSameOnManyThreads) {
  std::mt19937 rng(3);
  std::vector<FusedHint> hints;
  std::vector<EncodedHint> expected;
  for (int i = 0; i < 8; ++i) {
    hints.push_back(RealisticHint(rng, {256, 80}));
    expected.push_back(EncodeHint(hints.back()));
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 10; ++round) {
        for (size_t i = 0; i < hints.size(); ++i) {
          const EncodedHint encoded = EncodeHint(hints[i]);
          if (encoded.disparity_chunk != expected[i].disparity_chunk ||
              encoded.setting_chunk != expected[i].setting_chunk) {
            ++mismatches[t];
          }
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

TEST(HintEncodingTest, RejectsBadInput) {
  std::mt19937 rng(4);
  const FusedHint hint = RandomHint(rng, {8, 4}, 0.1);
  EXPECT_THROW(EncodeHint({hint.setting, hint.setting}), std::invalid_argument);
  EXPECT_THROW(EncodeHint({hint.disparity, hint.setting(cv::Rect(0, 0, 4, 4))}),
               std::invalid_argument);
  EXPECT_THROW(EncodeHint({cv::Mat(0, 0, CV_16SC1), cv::Mat(0, 0, CV_8UC1)}),
               std::invalid_argument);
  EXPECT_THROW(EncodeHint(hint, 10), std::invalid_argument);
  EXPECT_THROW(EncodeHint(hint, -1), std::invalid_argument);
}

// HDF5's own filters (through h5py) decode our chunks to the images, the datasets advertise the
// filters HDF5 gives shuffle + deflate, and our chunks are smaller than the ones HDF5 makes.
TEST(HintEncodingTest, ChunksDecodeThroughHdf5sFiltersAndAreSmallerThanItsOwn) {
  const auto dir = MakeScratchDir("hdf5_pipeline");
  const cv::Size size(1024, 320);
  std::mt19937 rng(5);
  std::vector<ImageRecord> records = {TestRecord(0), TestRecord(1), TestRecord(2)};
  const std::vector<FusedHint> hints = {RealisticHint(rng, size), RandomHint(rng, size, 0.3),
                                        RealisticHint(rng, size)};
  {
    HintStoreWriter writer((dir / "hints.h5").string(), TestAttributes(size.width, size.height),
                           records);
    for (size_t i = 0; i < hints.size(); ++i) {
      writer.WriteHint(i, EncodeHint(hints[i]), records[i]);
      for (const auto& [name, image] :
           {std::pair{"disparity", hints[i].disparity}, std::pair{"setting", hints[i].setting}}) {
        std::ofstream(dir / fmt::format("{}{}.raw", name, i), std::ios::binary)
            .write(reinterpret_cast<const char*>(image.data), image.total() * image.elemSize());
      }
    }
    writer.Close();
  }
  std::string output;
  ASSERT_EQ(RunPython(dir,
                      R"(
import h5py
with h5py.File('hints.h5', 'r') as ours, h5py.File('theirs.h5', 'w') as theirs:
    compared = 0
    for name in ('disparity', 'setting'):
        d = ours['hints'][name]
        t = theirs.create_dataset(name, shape=d.shape, dtype=d.dtype, chunks=d.chunks,
                                  shuffle=True, compression='gzip', compression_opts=)" +
                          std::to_string(kDefaultDeflateLevel) + R"(,
                                  fillvalue=d.fillvalue)
        ours_plist, theirs_plist = d.id.get_create_plist(), t.id.get_create_plist()
        assert ours_plist.get_nfilters() == theirs_plist.get_nfilters() == 2
        for k in range(2):
            assert ours_plist.get_filter(k)[:3] == theirs_plist.get_filter(k)[:3], k
        for i in range(d.shape[0]):
            image = d[i]
            assert image.tobytes() == open(f'{name}{i}.raw', 'rb').read(), (name, i)
            t[i] = image
            ours_mask, ours_bytes = d.id.read_direct_chunk((i, 0, 0))
            theirs_mask, theirs_bytes = t.id.read_direct_chunk((i, 0, 0))
            assert ours_mask == theirs_mask == 0, (name, i, ours_mask, theirs_mask)
            realistic = i != 1
            if realistic:
                assert len(ours_bytes) < len(theirs_bytes), (name, i, len(ours_bytes), len(theirs_bytes))
            print(name, i, 'ours', len(ours_bytes), 'theirs', len(theirs_bytes))
            compared += 1
print('decoded chunks:', compared)
)",
                      &output),
            0)
      << output;
  EXPECT_NE(output.find("decoded chunks: 6"), std::string::npos) << output;
}

// Hints with a confidence (random, 0 where there is no hint) for the SZIP tests.
FusedHint WithConfidence(FusedHint hint, std::mt19937& rng) {
  hint.confidence = cv::Mat(hint.disparity.size(), CV_8UC1);
  std::uniform_int_distribution<int> value(1, 255);
  for (int y = 0; y < hint.disparity.rows; ++y) {
    for (int x = 0; x < hint.disparity.cols; ++x) {
      hint.confidence.at<uint8_t>(y, x) =
          hint.disparity.at<int16_t>(y, x) > 0 ? static_cast<uint8_t>(value(rng)) : 0;
    }
  }
  return hint;
}

StoreAttributes SzipAttributes(cv::Size size) {
  StoreAttributes attributes = TestAttributes(size.width, size.height);
  attributes.codec = StoreCodec::kSzip;
  attributes.confidence_scale = "test";
  return attributes;
}

// A --codec szip store: the C++ reader returns every hint bit for bit, and its SZIP chunks are
// the bytes HDF5 itself writes through H5Pset_szip + H5Pset_fletcher32 (h5py decodes ours and
// encodes theirs: Debian's h5py reads and writes SZIP). Where SZIP does not shrink the data (the
// random hints) HDF5 skips SZIP for the chunk; ours stays SZIP-coded, a little larger, and
// decodes the same.
TEST(HintEncodingTest, SzipChunksRoundTripAndAreHdf5sOwnBytes) {
  ASSERT_EQ(StoreCodecUnavailable(StoreCodec::kSzip), "") << "Debian's HDF5 has SZIP";
  const auto dir = MakeScratchDir("szip_store");
  std::mt19937 rng(7);
  for (const cv::Size size : {cv::Size(1024, 320), cv::Size(37, 19), cv::Size(5000, 16)}) {
    const std::vector<ImageRecord> records = {TestRecord(0), TestRecord(1), TestRecord(2)};
    std::vector<FusedHint> hints = {WithConfidence(RealisticHint(rng, size), rng),
                                    WithConfidence(RandomHint(rng, size, 0.3), rng),
                                    WithConfidence(RealisticHint(rng, size), rng)};
    const std::string path = (dir / fmt::format("{}x{}.h5", size.width, size.height)).string();
    {
      HintStoreWriter writer(path, SzipAttributes(size), records);
      for (size_t row = 0; row < 3; ++row) {
        ImageRecord record = records[row];
        record.coverage = static_cast<float>(Coverage(hints[row]));
        writer.WriteHint(row, EncodeHint(hints[row], kDefaultDeflateLevel, StoreCodec::kSzip),
                         record);
      }
      writer.Close();
    }
    const HintStoreReader store(path);
    EXPECT_EQ(store.attributes().codec, StoreCodec::kSzip);
    for (size_t row = 0; row < 3; ++row) {
      const FusedHint read = store.ReadHint(row);
      EXPECT_EQ(cv::norm(read.disparity, hints[row].disparity, cv::NORM_INF), 0) << row;
      EXPECT_EQ(cv::norm(read.setting, hints[row].setting, cv::NORM_INF), 0) << row;
      EXPECT_EQ(cv::norm(read.confidence, hints[row].confidence, cv::NORM_INF), 0) << row;
    }
  }
  std::string output;
  ASSERT_EQ(RunPython(dir, R"(
import h5py
compared = 0
for size in ('1024x320', '37x19', '5000x16'):
    with h5py.File(size + '.h5', 'r') as ours, h5py.File(size + '-theirs.h5', 'w') as theirs:
        assert ours.attrs['codec'] == 'szip'
        d = ours['hints']['disparity']
        assert d.compression == 'szip' and d.compression_opts == ('nn', 8), d.compression_opts
        assert d.fletcher32
        t = theirs.create_dataset('disparity', shape=d.shape, dtype=d.dtype, chunks=d.chunks,
                                  compression='szip', compression_opts=('nn', 8),
                                  fletcher32=True, fillvalue=d.fillvalue)
        assert d.id.get_create_plist().get_filter(0)[:3] == t.id.get_create_plist().get_filter(0)[:3]
        for i in range(d.shape[0]):
            t[i] = d[i]
            ours_mask, ours_bytes = d.id.read_direct_chunk((i, 0, 0))
            theirs_mask, theirs_bytes = t.id.read_direct_chunk((i, 0, 0))
            assert ours_mask == 0, (size, i, ours_mask)
            if theirs_mask != 0:  # HDF5 skipped SZIP: the data did not shrink
                assert i == 1 and len(ours_bytes) > d[i].nbytes, (size, i, len(ours_bytes))
                continue
            assert ours_bytes == theirs_bytes, (size, i, len(ours_bytes), len(theirs_bytes))
            compared += 1
print('identical chunks:', compared)
)",
                      &output),
            0)
      << output;
  EXPECT_NE(output.find("identical chunks: 6"), std::string::npos) << output;
}

TEST(HintEncodingTest, ReportsTheCompressedSizeOfARealisticHint) {
  const cv::Size size(1024, 320);
  std::mt19937 rng(6);
  size_t disparity_bytes = 0, setting_bytes = 0;
  constexpr int kImages = 4;
  float coverage = 0.f;
  for (int i = 0; i < kImages; ++i) {
    const FusedHint hint = RealisticHint(rng, size);
    const EncodedHint encoded = EncodeHint(hint);
    disparity_bytes += encoded.disparity_chunk.size();
    setting_bytes += encoded.setting_chunk.size();
    coverage += Coverage(hint) / kImages;
  }
  disparity_bytes /= kImages;
  setting_bytes /= kImages;
  std::cout << "[ INFO     ] compressed 1024x320 hint (coverage " << coverage << ", deflate level "
            << kDefaultDeflateLevel << "): disparity " << disparity_bytes
            << " bytes (of 655360), setting " << setting_bytes << " bytes (of 327680), total "
            << disparity_bytes + setting_bytes << " bytes per image\n";
  EXPECT_LT(disparity_bytes, size.area() * 2u);
  EXPECT_LT(setting_bytes, size.area() * 1u);
}

}  // namespace
}  // namespace depth_hints::testing
