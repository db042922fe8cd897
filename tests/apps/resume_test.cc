// Crash safety: generate killed at random moments (SIGKILL), stopped by signals, or out of disk
// space leaves nothing that looks finished; re-running the same command resumes without
// recomputing journaled images and ends with the store of an uninterrupted run.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "cli_support.h"
#include "small_disk.h"
#include "store/hint_journal.h"
#include "store/hint_store_reader.h"
#include "store_equality.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// Images of a few hundred ms of work each on two cores: a job of a few seconds.
const char kJob[] = " --quiet --size 512x160 --sweep 1x32,3x32,3x48,3x64 --threads 2";

struct Sample {
  fs::path dir;
  std::string inputs;  // --kitti-root ... --split ...
};

Sample MakeSample(const std::string& name, int frames) {
  Sample sample;
  sample.dir = testing::MakeScratchDir(name);
  EXPECT_TRUE(testing::MakeSampleTree(sample.dir / "kitti", frames, {640, 200}));
  sample.inputs = testing::SampleInputs(sample.dir / "kitti");
  return sample;
}

// Starts `depth-hints ARGS` with output to `log`; returns its pid.
pid_t Start(const std::string& args, const fs::path& log) {
  const std::string command =
      "exec " + testing::DepthHintsBinary() + " " + args + " >" + log.string() + " 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Waits for `pid`; its exit status, or 128 + the signal that killed it.
int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The exit status of `pid` if it has ended (as Wait), else -1.
int Poll(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, WNOHANG) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

size_t JournaledImages(const fs::path& journal) {
  if (!fs::exists(journal)) return 0;
  return HintJournal::ReadEntries(journal.string()).size();
}

std::string ReadText(const fs::path& path) {
  std::ifstream file(path);
  return std::string((std::istreambuf_iterator<char>(file)), {});
}

// Runs generate on `sample` with `job` into `store`; a failure carries the status and output.
::testing::AssertionResult Generate(const Sample& sample, const fs::path& store,
                                    const std::string& job = kJob) {
  std::string output;
  const int status = testing::RunDepthHints(
      "generate" + sample.inputs + job + " --out " + store.string(), &output);
  if (status == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "generate exited " << status << ":\n" << output;
}

// Whether `pid` is still running (it is not reaped, so Wait still gives its status).
bool Running(pid_t pid) {
  siginfo_t info{};
  return waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == 0;
}

// Waits until `journal` holds `count` entries, `pid` has ended, or a minute has passed.
void AwaitJournaled(const fs::path& journal, size_t count, pid_t pid) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (JournaledImages(journal) < count && std::chrono::steady_clock::now() < deadline &&
         Running(pid)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// Kills are timed by the job's own progress, not by the clock, so that a fast or a slow machine
// sees the same number of them: each run is killed at a random moment within its first images.
TEST(Resume, SurvivesSigkillAtRandomMoments) {
  constexpr int kFrames = 48;
  const Sample sample = MakeSample("resume_kill", kFrames);
  const fs::path reference = sample.dir / "reference.h5";
  std::string output;
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(testing::RunDepthHints(
                "generate" + sample.inputs + kJob + " --out " + reference.string(), &output),
            0)
      << output;
  const int per_image_ms = std::max<int>(1, std::chrono::duration_cast<std::chrono::milliseconds>(
                                                std::chrono::steady_clock::now() - started)
                                                    .count() /
                                                kFrames);
  const fs::path store = sample.dir / "killed.h5";
  const fs::path journal = store.string() + ".journal";
  const std::string command = "generate" + sample.inputs + kJob + " --out " + store.string();
  std::mt19937 random(20191027);
  std::uniform_int_distribution<int> images_before_kill(0, 1);
  std::uniform_int_distribution<int> extra_ms(0, 3 * per_image_ms / 2);
  size_t journaled = 0;
  int kills = 0;
  for (int attempt = 0; attempt < 40 && kills < 12; ++attempt) {
    const size_t target = journaled + images_before_kill(random);
    const int extra = extra_ms(random);
    const pid_t pid = Start(command, sample.dir / "kill.log");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    int status = -1;
    while (JournaledImages(journal) < target && std::chrono::steady_clock::now() < deadline &&
           (status = Poll(pid)) < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (status < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(extra));
      kill(pid, SIGKILL);
      status = Wait(pid);
    }
    if (status == 128 + SIGKILL) ++kills;
    SCOPED_TRACE("run " + std::to_string(attempt) + " killed " + std::to_string(extra) +
                 " ms after image " + std::to_string(target) + ", status " +
                 std::to_string(status) + ":\n" + ReadText(sample.dir / "kill.log"));
    EXPECT_TRUE(status == 128 + SIGKILL || status == 0) << "a run failed";
    if (fs::exists(store)) {
      // Only a finished run renames its store into place; then it is the whole store.
      EXPECT_FALSE(fs::exists(store.string() + ".partial"));
      testing::ExpectSameImages(reference.string(), store.string());
      break;
    }
    const size_t now = JournaledImages(journal);
    EXPECT_GE(now, journaled) << "work was lost";
    journaled = now;
  }
  EXPECT_GE(kills, 10) << "too few runs were killed before they ended";
  EXPECT_GT(journaled, 0u) << "no run got past its start before it was killed";
  if (!fs::exists(store)) {
    ASSERT_EQ(testing::RunDepthHints(command, &output), 0) << output;
    const auto summary = nlohmann::json::parse(ReadText(sample.dir / "killed.summary.json"));
    EXPECT_EQ(summary["images_resumed"], journaled) << "journaled images were computed again";
  }
  testing::ExpectSameImages(reference.string(), store.string());
  EXPECT_FALSE(fs::exists(journal));
}

// A 12-frame job started in the background (its log DIR/first.log), once it has journaled an
// image.
struct RunningJob {
  Sample sample;
  fs::path store, journal;
  std::string command;
  pid_t first = -1;
};
RunningJob StartJournalingJob(const std::string& name) {
  RunningJob job{MakeSample(name, 12), {}, {}, {}};
  job.store = job.sample.dir / "hints.h5";
  job.journal = job.store.string() + ".journal";
  job.command = "generate" + job.sample.inputs + kJob + " --out " + job.store.string();
  job.first = Start(job.command, job.sample.dir / "first.log");
  AwaitJournaled(job.journal, 1, job.first);
  return job;
}

// Starting the same job twice (a requeued array task whose first copy still runs) must not let
// two runs write one journal.
TEST(Resume, ASecondRunOfTheSameJobIsRefusedWhileTheFirstRuns) {
  const auto& [sample, store, journal, command, first] = StartJournalingJob("resume_twice");
  std::string output;
  EXPECT_EQ(testing::RunDepthHints(command, &output), 1) << output;
  EXPECT_NE(output.find("another depth-hints run is making this store and writing this journal"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find(journal.string()), std::string::npos) << output;
  EXPECT_EQ(Wait(first), 0) << ReadText(sample.dir / "first.log");
  EXPECT_TRUE(fs::exists(store));
}

// Two copies of one job started at the same moment: the journal is created with O_EXCL and
// locked before anything else, so exactly one runs; the other changes nothing, and the journal
// of the one that runs is never removed under it.
TEST(Resume, OfTwoRunsStartedTogetherExactlyOneMakesTheStore) {
  const Sample sample = MakeSample("resume_together", 6);
  for (int round = 0; round < 3; ++round) {
    const fs::path store = sample.dir / ("together" + std::to_string(round) + ".h5");
    const std::string command = "generate" + sample.inputs + kJob + " --out " + store.string();
    const pid_t first = Start(command, sample.dir / "first.log");
    const pid_t second = Start(command, sample.dir / "second.log");
    const int statuses[2] = {Wait(first), Wait(second)};
    const std::string logs[2] = {ReadText(sample.dir / "first.log"),
                                 ReadText(sample.dir / "second.log")};
    SCOPED_TRACE("round " + std::to_string(round) + ":\n" + logs[0] + "\n" + logs[1]);
    ASSERT_EQ(std::min(statuses[0], statuses[1]), 0);
    ASSERT_EQ(std::max(statuses[0], statuses[1]), 1);
    const std::string& refused = logs[statuses[0] == 0 ? 1 : 0];
    EXPECT_NE(refused.find(store.string() + ".journal: another depth-hints run is making this "
                                            "store"),
              std::string::npos);
    const auto summary = nlohmann::json::parse(
        ReadText(sample.dir / ("together" + std::to_string(round) + ".summary.json")));
    EXPECT_EQ(summary["images_done"], 12);
    EXPECT_EQ(summary["images_resumed"], 0) << "the work was split between the two runs";
    EXPECT_EQ(HintStoreReader(store.string()).size(), 12u);
    EXPECT_FALSE(fs::exists(store.string() + ".journal"));
  }
}

// --restart while the job runs: it must not remove the live journal (it did, and then both ran).
TEST(Resume, ARestartWhileTheJobRunsLeavesItsJournal) {
  const auto& [sample, store, journal, command, first] = StartJournalingJob("resume_restart_live");
  struct stat before {};
  ASSERT_EQ(stat(journal.c_str(), &before), 0);
  std::string output;
  EXPECT_EQ(testing::RunDepthHints(command + " --restart", &output), 1) << output;
  EXPECT_NE(output.find("another depth-hints run is making this store"), std::string::npos)
      << output;
  struct stat after {};
  if (Running(first)) {
    ASSERT_EQ(stat(journal.c_str(), &after), 0) << "the live journal was removed";
    EXPECT_EQ(after.st_ino, before.st_ino) << "the live journal was replaced";
  }
  EXPECT_EQ(Wait(first), 0) << ReadText(sample.dir / "first.log");
  const auto summary = nlohmann::json::parse(ReadText(sample.dir / "hints.summary.json"));
  EXPECT_EQ(summary["images_done"], 24);
  EXPECT_EQ(HintStoreReader(store.string()).size(), 24u);
}

// --restart replaces a complete store only with a complete one: stopped midway, the old store is
// there as it was; the same command without --restart then finishes the new job.
TEST(Resume, ARestartKeepsTheCompleteStoreUntilTheNewOneIsComplete) {
  const Sample sample = MakeSample("resume_restart_keeps", 12);
  const fs::path store = sample.dir / "kept.h5";
  const fs::path old_copy = sample.dir / "old.h5";
  ASSERT_TRUE(Generate(sample, old_copy));
  fs::copy_file(old_copy, store);
  const std::string command =
      "generate" + sample.inputs + kJob + " --keep-confidence --out " + store.string();
  const fs::path journal = store.string() + ".journal";
  const pid_t pid = Start(command + " --restart", sample.dir / "restart.log");
  AwaitJournaled(journal, 1, pid);
  kill(pid, SIGTERM);
  ASSERT_EQ(Wait(pid), 75) << ReadText(sample.dir / "restart.log");
  ASSERT_TRUE(fs::exists(store))
      << "the complete store was removed before its replacement was made";
  testing::ExpectSameImages(old_copy.string(), store.string());
  EXPECT_TRUE(HintStoreReader(store.string()).confidence_scale().empty());
  // The stopped --restart run is resumed by the same job without --restart.
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(command, &output), 0) << output;
  const auto summary = nlohmann::json::parse(ReadText(sample.dir / "kept.summary.json"));
  EXPECT_GT(summary["images_resumed"].get<int>(), 0);
  EXPECT_FALSE(HintStoreReader(store.string()).confidence_scale().empty());
  EXPECT_FALSE(fs::exists(journal));
}

// One damaged entry in the middle of a journal costs that image only; the run says so.
TEST(Resume, ADamagedJournalEntryCostsOnlyItsImage) {
  const Sample sample = MakeSample("resume_damaged_entry", 10);
  const fs::path reference = sample.dir / "reference.h5";
  ASSERT_TRUE(Generate(sample, reference));
  const fs::path store = sample.dir / "damaged.h5";
  const fs::path journal = store.string() + ".journal";
  const std::string command = "generate" + sample.inputs + kJob + " --out " + store.string();
  const pid_t pid = Start(command, sample.dir / "stop.log");
  AwaitJournaled(journal, 4, pid);
  kill(pid, SIGTERM);
  ASSERT_EQ(Wait(pid), 75) << ReadText(sample.dir / "stop.log");
  const std::vector<JournalEntry> entries = HintJournal::ReadEntries(journal.string());
  ASSERT_GE(entries.size(), 4u);
  {
    std::fstream file(journal, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(entries[1].chunks_offset + 10));
    file.put('\x7f');
  }
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(command, &output), 0) << output;
  EXPECT_NE(output.find("generate: 1 damaged entries of " + journal.string() + " were dropped"),
            std::string::npos)
      << output;
  const auto summary = nlohmann::json::parse(ReadText(sample.dir / "damaged.summary.json"));
  EXPECT_EQ(summary["journal_entries_dropped"], 1);
  EXPECT_EQ(summary["images_resumed"], entries.size() - 1) << "good entries were dropped";
  testing::ExpectSameImages(reference.string(), store.string());
}

TEST(Resume, StopSignalsEndCleanlyWithTheResumableStatus) {
  const Sample sample = MakeSample("resume_signals", 20);
  const fs::path reference = sample.dir / "reference.h5";
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(
                "generate" + sample.inputs + kJob + " --out " + reference.string(), &output),
            0)
      << output;
  const fs::path store = sample.dir / "stopped.h5";
  const fs::path journal = store.string() + ".journal";
  const std::string command = "generate" + sample.inputs + kJob + " --out " + store.string();
  size_t journaled = 0;
  for (int signal_number : {SIGTERM, SIGUSR1, SIGINT, SIGHUP}) {
    const fs::path log = sample.dir / "stop.log";
    const pid_t pid = Start(command, log);
    // Signal once the run has journaled a new image, so it stops with work left.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (JournaledImages(journal) <= journaled && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(pid, signal_number);
    const int status = Wait(pid);
    const std::string text = ReadText(log);
    ASSERT_EQ(status, 75) << strsignal(signal_number) << ":\n" << text;
    // Acknowledged at once, with what happens next; the stop message does not call the images
    // not made yet "kept".
    EXPECT_NE(text.find(": stopping after the "), std::string::npos) << text;
    EXPECT_NE(text.find(" images in flight ("), std::string::npos) << text;
    EXPECT_NE(text.find(signal_number == SIGINT ? "(Ctrl-C again to stop now)"
                                                : "(send it again to stop now)"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("are not made yet: run the same command again to make them"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("images made so far are kept in " + journal.string()), std::string::npos)
        << text;
    EXPECT_FALSE(fs::exists(store));
    const auto summary = nlohmann::json::parse(ReadText(sample.dir / "stopped.summary.json"));
    EXPECT_EQ(summary["complete"], false);
    EXPECT_EQ(summary["images_done"], JournaledImages(journal));
    EXPECT_GT(summary["images_pending"].get<int>(), 0);
    journaled = JournaledImages(journal);
  }
  ASSERT_EQ(testing::RunDepthHints(command, &output), 0) << output;
  testing::ExpectSameImages(reference.string(), store.string());
}

TEST(Resume, ASecondSignalStopsAtOnceWithTheResumableStatus) {
  const Sample sample = MakeSample("resume_second_signal", 8);
  const fs::path store = sample.dir / "stopped.h5";
  const fs::path journal = store.string() + ".journal";
  const std::string command = "generate" + sample.inputs + kJob + " --out " + store.string();
  const fs::path log = sample.dir / "stop.log";
  const pid_t pid = Start(command, log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (JournaledImages(journal) == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGINT);
  const int status = Wait(pid);
  const std::string text = ReadText(log);
  // Whether the first stop had finished or the second cut it short, the status is 75.
  ASSERT_EQ(status, 75) << text;
  EXPECT_NE(text.find("(Ctrl-C again to stop now)"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(store));
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(command, &output), 0) << output;
  EXPECT_TRUE(fs::exists(store));
}

using testing::SmallDisk;

// Runs `command`, which must stop for want of room for the store at `store` (its folder named),
// leaving neither the store nor its .partial and keeping the `journaled` images of its journal.
void ExpectNoRoomForTheStore(const std::string& command, const fs::path& store, size_t journaled) {
  std::string output;
  EXPECT_EQ(testing::RunDepthHints(command, &output), 1) << output;
  EXPECT_NE(output.find(store.parent_path().string() + ": no space left on device for the store"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("re-run the same command"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(store)) << output;
  EXPECT_FALSE(fs::exists(store.string() + ".partial")) << output;
  EXPECT_EQ(JournaledImages(store.string() + ".journal"), journaled) << output;
}

TEST(Resume, FullDiskFailsClearlyAndResumesOnceThereIsSpace) {
  const Sample sample = MakeSample("resume_full_disk", 15);
  const fs::path reference = sample.dir / "reference.h5";
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(
                "generate" + sample.inputs + kJob + " --out " + reference.string(), &output),
            0)
      << output;
  const uintmax_t store_bytes = fs::file_size(reference);
  const fs::path disk_dir = sample.dir / "disk";
  fs::create_directories(disk_dir);
  SmallDisk disk(disk_dir);
  if (!disk.mounted()) {
    GTEST_SKIP() << "cannot mount a small tmpfs at " << disk_dir << " (" << disk.error()
                 << "): this test needs root or CAP_SYS_ADMIN";
  }
  ASSERT_GT(store_bytes, 1200u * 1024u) << "the job must not fit the small disk";
  const fs::path store = disk_dir / "hints.h5";
  const std::string command = "generate" + sample.inputs + kJob + " --out " + store.string();

  // The journal fills the disk.
  EXPECT_EQ(testing::RunDepthHints(command, &output), 1) << output;
  EXPECT_NE(output.find("No space left on device"), std::string::npos) << output;
  EXPECT_NE(output.find(store.string() + ".journal"), std::string::npos) << output;
  EXPECT_NE(output.find("re-run the same command"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(store));
  const size_t journaled = JournaledImages(store.string() + ".journal");
  EXPECT_GT(journaled, 0u);

  // Room for the journal, not for the store made from it.
  ASSERT_TRUE(disk.Resize(std::to_string(store_bytes * 3 / 2 / 1024) + "k"));
  ExpectNoRoomForTheStore(command, store, 30);

  ASSERT_TRUE(disk.Resize("64m"));
  ASSERT_EQ(testing::RunDepthHints(command, &output), 0) << output;
  const auto summary = nlohmann::json::parse(ReadText(disk_dir / "hints.summary.json"));
  EXPECT_EQ(summary["images_resumed"], 30);
  testing::ExpectSameImages(reference.string(), store.string());
}

// With --keep-confidence the store holds confidence chunks too; the room check left them out,
// passed, and HDF5 then ran out of space writing the store and crashed (exit 139).
TEST(Resume, AFullDiskWhileAStoreWithConfidenceIsMadeFailsClearly) {
  const Sample sample = MakeSample("resume_full_disk_confidence", 40);
  const std::string job = kJob + std::string(" --keep-confidence");
  const fs::path reference = sample.dir / "reference.h5";
  const fs::path plain = sample.dir / "plain.h5";
  ASSERT_TRUE(Generate(sample, reference, job));
  ASSERT_TRUE(Generate(sample, plain));
  const uintmax_t store_bytes = fs::file_size(reference);
  const uintmax_t confidence_bytes = store_bytes - fs::file_size(plain);
  // Beyond the check's 1 MiB of slack, so that leaving the confidence out lets the check pass.
  ASSERT_GT(confidence_bytes, 2300u * 1024u);
  const fs::path disk_dir = sample.dir / "disk";
  fs::create_directories(disk_dir);
  SmallDisk disk(disk_dir);
  if (!disk.mounted()) {
    GTEST_SKIP() << "cannot mount a small tmpfs at " << disk_dir << " (" << disk.error()
                 << "): this test needs root or CAP_SYS_ADMIN";
  }
  // Room for the journal (about the store's size) and for the store without half its
  // confidence chunks: less than the store needs, more than the check without them asked for.
  ASSERT_TRUE(disk.Resize(std::to_string((2 * store_bytes - confidence_bytes / 2) / 1024) + "k"));
  const fs::path store = disk_dir / "hints.h5";
  const std::string command = "generate" + sample.inputs + job + " --out " + store.string();
  ExpectNoRoomForTheStore(command, store, 80);

  ASSERT_TRUE(disk.Resize("64m"));
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(command, &output), 0) << output;
  testing::ExpectSameImages(reference.string(), store.string());
}

}  // namespace
}  // namespace depth_hints
