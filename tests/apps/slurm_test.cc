// pipelines/slurm on a real Slurm (22.05 in Debian 12): a one-node cluster on localhost
// (tests/apps/slurm_cluster.sh, tasks bound to cores) runs the array job and the dependent merge
// over the synthetic sample; the merged store equals, image by image, a single-process run, each
// step gets the cores of its task, and a task stopped before its time limit requeues itself.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "cli_support.h"
#include "store_equality.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = fs::path(__FILE__).parent_path().parent_path().parent_path();

// Starts the cluster; stops the daemons it started when it goes out of scope.
class LocalSlurm {
 public:
  explicit LocalSlurm(const fs::path& dir) : dir_(dir) {
    status_ = testing::RunShell(Script() + " start " + dir.string(), &output_);
  }
  ~LocalSlurm() {
    std::string ignored;
    testing::RunShell(Script() + " stop " + dir_.string(), &ignored);
  }
  bool up() const { return status_ == 0; }
  const std::string& output() const { return output_; }
  // `command` with this cluster's configuration.
  std::string With(const std::string& command) const {
    return "SLURM_CONF=" + (dir_ / "slurm.conf").string() + " " + command;
  }

 private:
  static std::string Script() { return (kSource / "tests/apps/slurm_cluster.sh").string(); }
  fs::path dir_;
  int status_ = -1;
  std::string output_;
};

// A sample tree of `frames` frames under DIR/kitti with `extra_split_lines` appended to its split
// list, and the settings of pipelines/slurm/submit.sh for it (merged store DIR/run/hints.h5).
struct SlurmJob {
  fs::path dir, merged;
  std::string settings;
};
SlurmJob MakeJob(const fs::path& dir, int frames, const std::string& depth_hints,
                 const std::string& settings) {
  EXPECT_TRUE(testing::MakeSampleTree(dir / "kitti", frames));
  SlurmJob job{dir, dir / "run" / "hints.h5", {}};
  job.settings = "DEPTH_HINTS=" + depth_hints + " KITTI_ROOT=" + (dir / "kitti").string() +
                 " SPLIT=" + (dir / "kitti" / "split.txt").string() + " OUT=" +
                 job.merged.string() + " TIME=00:05:00 EXTRA_GENERATE_ARGS='" +
                 testing::kSmallJob + "' " + settings + " ";
  return job;
}

// The job of DIR/kitti in one process (no shards) into DIR/single.h5; its exit status.
int RunSingle(const fs::path& dir) {
  std::string output;
  const int status = testing::RunDepthHints("generate --shard off" +
                                                testing::SampleInputs(dir / "kitti") +
                                                testing::kSmallJob + " --out " +
                                                (dir / "single.h5").string(),
                                            &output);
  if (status != 0) std::cout << output;
  return status;
}

// Submits `job` and waits (bounded) until the queue is empty; returns the jobs' logs.
std::string SubmitAndWait(const LocalSlurm& slurm, const SlurmJob& job) {
  std::string output;
  EXPECT_EQ(testing::RunShell(
                slurm.With(job.settings + (kSource / "pipelines/slurm/submit.sh").string()),
                &output),
            0)
      << output;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  std::string queue;
  do {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    EXPECT_EQ(testing::RunShell(slurm.With("squeue -h -o '%i %T %r'"), &queue), 0) << queue;
  } while (!queue.empty() && std::chrono::steady_clock::now() < deadline);
  std::string logs;
  testing::RunShell("tail -n 30 " + (job.dir / "run" / "logs").string() + "/*", &logs);
  EXPECT_TRUE(queue.empty()) << "jobs still queued after 240 s:\n" << queue << logs;
  return logs;
}

// A stand-in for depth-hints: for generate (the shard step) it records the step's CPU affinity
// (Cpus_allowed_list) in DIR/affinity.log, then, for task 0 while DIR/stops_left holds a count
// above 0, counts it down and exits 75 as generate does when stopped before its time limit;
// else, and for merge, it runs depth-hints.
std::string SteppedDepthHints(const fs::path& dir, int stops) {
  const fs::path script = dir / "depth-hints-step.sh";
  std::ofstream(script) << "#!/usr/bin/env bash\n"
                        << "if [[ $1 == generate ]]; then\n"
                        << "  grep Cpus_allowed_list: /proc/self/status | cut -f2 >> " << dir
                        << "/affinity.log\n"
                        << "  left=$(cat " << dir << "/stops_left)\n"
                        << "fi\n"
                        << "if [[ $1 == generate && $SLURM_ARRAY_TASK_ID == 0 && $left -gt 0 ]]; then\n"
                        << "  echo $((left - 1)) > " << dir << "/stops_left; exit 75\n"
                        << "fi\n"
                        << "exec " << testing::DepthHintsBinary() << " \"$@\"\n";
  std::ofstream(dir / "stops_left") << stops << "\n";
  fs::permissions(script, fs::perms::owner_exec, fs::perm_options::add);
  return script.string();
}

// The number of CPUs in a Cpus_allowed_list such as "0-1" or "0,2-3".
int CpuCount(const std::string& list) {
  int count = 0;
  std::stringstream ranges(list);
  for (std::string range; std::getline(ranges, range, ',');) {
    const size_t dash = range.find('-');
    count += dash == std::string::npos ? 1 : std::stoi(range.substr(dash + 1)) -
                                                 std::stoi(range.substr(0, dash)) + 1;
  }
  return count;
}

// Each test gets a scratch folder named after it and a cluster of its own, or skips saying why.
class Slurm : public ::testing::Test {
 protected:
  void SetUp() override {
    // Short: munged's socket path under it must stay within 108 bytes.
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = testing::MakeScratchDir("slurm_" + test.substr(0, 16));
    slurm_ = std::make_unique<LocalSlurm>(dir_ / "cluster");
    if (!slurm_->up()) {
      GTEST_SKIP() << "the Slurm daemons cannot start here, so pipelines/slurm is not tested:\n"
                   << slurm_->output();
    }
  }
  fs::path dir_;
  std::unique_ptr<LocalSlurm> slurm_;
};

TEST_F(Slurm, ArrayJobAndMergeMakeTheStoreOfOneRun) {
  const fs::path& dir = dir_;
  const SlurmJob job = MakeJob(dir, 9, testing::DepthHintsBinary(), "SHARDS=4 CPUS=1");
  std::ofstream(dir / "kitti" / "split.txt", std::ios::app) << "2000_01_01/missing 3 l\n";
  ASSERT_EQ(RunSingle(dir), 3);

  const std::string logs = SubmitAndWait(*slurm_, job);
  ASSERT_TRUE(fs::exists(job.merged)) << logs;
  for (int index = 0; index < 4; ++index) {
    EXPECT_TRUE(fs::exists(dir / "run" / ("hints.shard-" + std::to_string(index) + "-of-4.h5")));
  }
  EXPECT_NE(logs.find("merge: 4 shards, 19 images: 18 done, 1 failed"), std::string::npos) << logs;
  testing::ExpectSameImages((dir / "single.h5").string(), job.merged.string());
}

// Slurm 22.05 and later: a step no longer inherits --cpus-per-task, so with tasks bound to cores
// a bare srun runs on one core. Each shard step must see its task's 2 CPUs. Task 0 is stopped
// once before its time limit: it requeues itself and the merge still runs, with no one there.
TEST_F(Slurm, StepsGetTheirTasksCoresAndAStoppedTaskRequeuesItself) {
  const fs::path& dir = dir_;
  const SlurmJob job =
      MakeJob(dir, 4, SteppedDepthHints(dir, 1), "SHARDS=2 CPUS=2 ARRAY_THROTTLE=1 MAX_REQUEUES=2");
  ASSERT_EQ(RunSingle(dir), 0);

  const std::string logs = SubmitAndWait(*slurm_, job);
  EXPECT_NE(logs.find("requeueing job"), std::string::npos) << logs;
  EXPECT_NE(logs.find("merge: 2 shards, 8 images: 8 done"), std::string::npos) << logs;
  ASSERT_TRUE(fs::exists(job.merged)) << logs;
  testing::ExpectSameImages((dir / "single.h5").string(), job.merged.string());
  std::ifstream affinity(dir / "affinity.log");
  int steps = 0;
  for (std::string cpus; std::getline(affinity, cpus); ++steps) {
    EXPECT_EQ(CpuCount(cpus), 2) << "a shard step ran on CPUs " << cpus;
  }
  EXPECT_EQ(steps, 3) << "task 0 twice (stopped, then requeued), task 1 once";
}

// The requeues are bounded: a task stopped more often than MAX_REQUEUES fails, and the merge,
// which needs every task, is cancelled instead of waiting for ever.
TEST_F(Slurm, ATaskStoppedMoreThanMaxRequeuesFailsAndTheMergeIsCancelled) {
  const fs::path& dir = dir_;
  const SlurmJob job = MakeJob(dir, 2, SteppedDepthHints(dir, 5), "SHARDS=2 CPUS=1 MAX_REQUEUES=1");
  const std::string logs = SubmitAndWait(*slurm_, job);
  EXPECT_NE(logs.find("requeue 1 of at most 1"), std::string::npos) << logs;
  EXPECT_NE(logs.find("stopped again after 1 requeues"), std::string::npos) << logs;
  EXPECT_FALSE(fs::exists(job.merged)) << logs;
  std::ifstream left(dir / "stops_left");
  int stops_left = -1;
  left >> stops_left;
  EXPECT_EQ(stops_left, 3) << "task 0 ran exactly twice";
}

}  // namespace
}  // namespace depth_hints
