// The journal keeps exactly the entries written whole: a torn end (kill or full disk) is cut at
// any byte, a journal of another job is refused, one run writes it at a time.
#include "store/hint_journal.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

EncodedHint Hint(uint8_t seed, size_t bytes) {
  EncodedHint hint;
  hint.size = cv::Size(32, 16);
  for (size_t i = 0; i < bytes; ++i) {
    hint.disparity_chunk.push_back(static_cast<uint8_t>(seed + i));
    hint.setting_chunk.push_back(static_cast<uint8_t>(seed * 3 + i));
  }
  return hint;
}

ImageRecord Record(int width, float coverage) {
  ImageRecord record;
  record.source_width = width;
  record.source_height = width / 3;
  record.coverage = coverage;
  return record;
}

TEST(HintJournal, ReopenedJournalHoldsWhatWasAppended) {
  const fs::path path = testing::MakeScratchDir("journal_reopen") / "h.h5.journal";
  {
    HintJournal journal(path.string(), "job A");
    EXPECT_TRUE(journal.loaded().empty());
    journal.Append(4, "seq 4 l", Record(300, 0.5f), Hint(1, 100));
    journal.Append(2, "seq 2 r", Record(600, 0.25f), Hint(7, 40));
    journal.Sync();
  }
  HintJournal journal(path.string(), "job A");
  ASSERT_EQ(journal.loaded().size(), 2u);
  const JournalEntry& second = journal.loaded()[1];
  EXPECT_EQ(second.row, 2u);
  EXPECT_EQ(second.image, "seq 2 r");
  EXPECT_EQ(second.source_width, 600);
  EXPECT_EQ(second.source_height, 200);
  EXPECT_EQ(second.coverage, 0.25f);
  const EncodedHint hint = journal.ReadHint(second);
  EXPECT_EQ(hint.size, cv::Size(32, 16));
  EXPECT_EQ(hint.disparity_chunk, Hint(7, 40).disparity_chunk);
  EXPECT_EQ(hint.setting_chunk, Hint(7, 40).setting_chunk);
  EXPECT_EQ(HintJournal::ReadEntries(path.string()).size(), 2u);
}

TEST(HintJournal, CutsATornLastEntryAtEveryByte) {
  const fs::path dir = testing::MakeScratchDir("journal_torn");
  const fs::path path = dir / "h.journal";
  uint64_t whole_size = 0;
  {
    HintJournal journal(path.string(), "job");
    journal.Append(0, "a", Record(10, 0.1f), Hint(1, 30));
    whole_size = fs::file_size(path);
    journal.Append(1, "b", Record(20, 0.2f), Hint(2, 30));
  }
  const uint64_t full_size = fs::file_size(path);
  const fs::path copy = dir / "copy.journal";
  for (uint64_t size = whole_size; size < full_size; ++size) {
    fs::copy_file(path, copy, fs::copy_options::overwrite_existing);
    fs::resize_file(copy, size);
    HintJournal journal(copy.string(), "job");
    ASSERT_EQ(journal.loaded().size(), 1u) << "cut at " << size;
    EXPECT_EQ(fs::file_size(copy), whole_size);
    // Appending after the cut gives a journal with both entries again.
    journal.Append(1, "b", Record(20, 0.2f), Hint(2, 30));
  }
  EXPECT_EQ(HintJournal(copy.string(), "job").loaded().size(), 2u);
}

// Counting a journal that a run is appending to must not cut the entry being written.
TEST(HintJournal, ReadingLeavesATornEndForItsWriter) {
  const fs::path path = testing::MakeScratchDir("journal_read") / "h.journal";
  {
    HintJournal journal(path.string(), "job");
    journal.Append(0, "a", Record(10, 0.1f), Hint(1, 30));
    journal.Append(1, "b", Record(20, 0.2f), Hint(2, 30));
  }
  const uint64_t torn_size = fs::file_size(path) - 7;
  fs::resize_file(path, torn_size);
  const std::vector<JournalEntry> entries = HintJournal::ReadEntries(path.string());
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].image, "a");
  EXPECT_EQ(fs::file_size(path), torn_size);
}

// Between its O_EXCL creation and its header, a journal is empty: a reader sees no entries
// (a progress check polling it must not fail), and an open takes it as new.
TEST(HintJournal, AJournalBeingCreatedReadsAsEmpty) {
  const fs::path path = testing::MakeScratchDir("journal_empty") / "h.journal";
  std::ofstream(path).close();
  EXPECT_TRUE(HintJournal::ReadEntries(path.string()).empty());
  HintJournal journal(path.string(), "job");
  EXPECT_TRUE(journal.created());
  journal.Append(0, "a", Record(10, 0.1f), Hint(1, 30));
  EXPECT_EQ(HintJournal::ReadEntries(path.string()).size(), 1u);
}

TEST(HintJournal, OneWriterAtATime) {
  const fs::path path = testing::MakeScratchDir("journal_lock") / "h.journal";
  {
    HintJournal first(path.string(), "job");
    first.Append(0, "a", Record(10, 0.1f), Hint(1, 30));
    try {
      HintJournal second(path.string(), "job");
      FAIL() << "two writers opened one journal";
    } catch (const StoreError& error) {
      EXPECT_NE(std::string(error.what()).find("another depth-hints run"), std::string::npos)
          << error.what();
      EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos);
    }
    first.Append(1, "b", Record(20, 0.2f), Hint(2, 30));
  }
  EXPECT_EQ(HintJournal(path.string(), "job").loaded().size(), 2u);
}

TEST(HintJournal, DropsAnEntryWhoseBytesChanged) {
  const fs::path path = testing::MakeScratchDir("journal_flip") / "h.journal";
  {
    HintJournal journal(path.string(), "job");
    journal.Append(0, "a", Record(10, 0.1f), Hint(1, 30));
    journal.Append(1, "b", Record(20, 0.2f), Hint(2, 30));
  }
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(-5, std::ios::end);
  file.put('\x5a');
  file.close();
  EXPECT_EQ(HintJournal(path.string(), "job").loaded().size(), 1u);
}

// A byte changed inside an entry, or in the length that says where the next one starts, costs
// that entry only: the whole entries after it are kept, and the dropped one is counted.
TEST(HintJournal, ADamagedEntryCostsOnlyItself) {
  const fs::path dir = testing::MakeScratchDir("journal_damaged_middle");
  const fs::path path = dir / "h.journal";
  uint64_t second_entry = 0;
  {
    HintJournal journal(path.string(), "job");
    journal.Append(0, "a", Record(10, 0.1f), Hint(1, 30));
    second_entry = fs::file_size(path);
    journal.Append(1, "b", Record(20, 0.2f), Hint(2, 30));
    journal.Append(2, "c", Record(30, 0.3f), Hint(3, 30));
    journal.Append(3, "d", Record(40, 0.4f), Hint(4, 30));
  }
  // In b's payload; in b's payload length (it then reaches into c).
  for (const uint64_t offset : {second_entry + 40, second_entry + 4}) {
    const fs::path copy = dir / "copy.journal";
    fs::copy_file(path, copy, fs::copy_options::overwrite_existing);
    std::fstream file(copy, std::ios::in | std::ios::out | std::ios::binary);
    file.seekg(static_cast<std::streamoff>(offset));
    const char byte = static_cast<char>(file.get() ^ 0x10);
    file.seekp(static_cast<std::streamoff>(offset));
    file.put(byte);
    file.close();
    HintJournal journal(copy.string(), "job");
    SCOPED_TRACE("byte " + std::to_string(offset - second_entry) + " of the second entry");
    ASSERT_EQ(journal.loaded().size(), 3u);
    EXPECT_EQ(journal.loaded()[1].image, "c");
    EXPECT_EQ(journal.loaded()[2].image, "d");
    EXPECT_EQ(journal.ReadHint(journal.loaded()[2]).disparity_chunk, Hint(4, 30).disparity_chunk);
    EXPECT_EQ(journal.dropped(), 1u);
    EXPECT_FALSE(journal.created());
    // Appended after the last whole entry, the new one is found on the next open.
    journal.Append(1, "b", Record(20, 0.2f), Hint(2, 30));
    EXPECT_EQ(HintJournal::ReadEntries(copy.string()).size(), 4u);
  }
}

// Two runs opening a journal that does not exist yet at the same moment: exactly one gets it,
// and the file it holds is the one at the path (it was neither replaced nor removed).
TEST(HintJournal, OfTwoOpensRacingToCreateItExactlyOneWins) {
  const fs::path path = testing::MakeScratchDir("journal_race") / "h.journal";
  for (int round = 0; round < 200; ++round) {
    fs::remove(path);
    std::atomic<int> ready{0};
    std::unique_ptr<HintJournal> opened[2];
    std::string refused[2];
    const auto open = [&](int which) {
      ++ready;
      while (ready < 2) {
      }
      try {
        opened[which] = std::make_unique<HintJournal>(path.string(), "job");
      } catch (const StoreError& error) {
        refused[which] = error.what();
      }
    };
    std::thread first(open, 0), second(open, 1);
    first.join();
    second.join();
    ASSERT_EQ(!!opened[0] + !!opened[1], 1) << "round " << round;
    HintJournal& winner = opened[0] ? *opened[0] : *opened[1];
    EXPECT_NE((refused[0] + refused[1]).find("another depth-hints run is making this store"),
              std::string::npos)
        << refused[0] << refused[1];
    winner.Append(0, "a", Record(10, 0.1f), Hint(1, 30));
    ASSERT_EQ(HintJournal::ReadEntries(path.string()).size(), 1u) << "round " << round;
  }
}

// --restart discards a journal only once it holds the lock: never the one a run is writing.
TEST(HintJournal, StartingOverLeavesTheJournalOfARunningWriter) {
  const fs::path path = testing::MakeScratchDir("journal_start_over") / "h.journal";
  HintJournal running(path.string(), "job");
  running.Append(0, "a", Record(10, 0.1f), Hint(1, 30));
  EXPECT_THROW(HintJournal(path.string(), "other job", true), StoreError);
  EXPECT_EQ(HintJournal::ReadEntries(path.string()).size(), 1u);
  running.Append(1, "b", Record(20, 0.2f), Hint(2, 30));
  running.Remove();
  EXPECT_FALSE(fs::exists(path));
  {
    HintJournal restarted(path.string(), "other job", true);
    EXPECT_TRUE(restarted.created());
    restarted.Append(0, "x", Record(10, 0.1f), Hint(1, 30));
  }
  HintJournal again(path.string(), "other job", true);
  EXPECT_TRUE(again.created());
  EXPECT_TRUE(again.loaded().empty());
}

TEST(HintJournal, RefusesTheJournalOfAnotherJobAndOtherFiles) {
  const fs::path dir = testing::MakeScratchDir("journal_job");
  const fs::path path = dir / "h.journal";
  HintJournal(path.string(), "split sha 1").Append(0, "a", Record(1, 0), Hint(0, 3));
  try {
    HintJournal journal(path.string(), "split sha 2");
    FAIL() << "a journal of another job was resumed";
  } catch (const StoreError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("split sha 1"), std::string::npos) << error.what();
  }
  std::ofstream(dir / "not_a_journal") << "hello";
  EXPECT_THROW(HintJournal((dir / "not_a_journal").string(), "job"), StoreError);
  EXPECT_EQ(fs::file_size(dir / "not_a_journal"), 5u);
}

// Lengths read from a journal are checked against the file's size before anything is
// allocated: a header declaring a 4 GB job text is refused, an entry declaring 4 GB is torn.
TEST(HintJournal, LengthsBeyondTheFileAreNotAllocated) {
  const fs::path dir = testing::MakeScratchDir("journal_lengths");
  const fs::path path = dir / "h.journal";
  HintJournal(path.string(), "jobtext").Append(0, "a", Record(1, 0), Hint(0, 3));
  const auto patch = [](const fs::path& file, size_t offset, uint32_t value) {
    std::fstream stream(file, std::ios::in | std::ios::out | std::ios::binary);
    stream.seekp(static_cast<std::streamoff>(offset));
    stream.write(reinterpret_cast<const char*>(&value), sizeof(value));
  };
  std::string bytes;
  {
    std::ifstream file(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(file), {});
  }
  const size_t job = bytes.find("jobtext");
  ASSERT_NE(job, std::string::npos);
  const size_t entries = job + 7 + 4;  // after the job text and its CRC

  fs::copy_file(path, dir / "entry.journal");
  patch(dir / "entry.journal", entries + 4, 0xFFFFFF00u);  // the entry's payload length
  EXPECT_EQ(HintJournal((dir / "entry.journal").string(), "jobtext").loaded().size(), 0u);

  patch(path, job - 4, 0xFFFFFFF0u);  // the job text's length
  try {
    HintJournal journal(path.string(), "jobtext");
    FAIL() << "a header longer than the file was read";
  } catch (const StoreError& error) {
    EXPECT_NE(std::string(error.what()).find("damaged header"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace depth_hints
