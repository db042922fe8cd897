// The output rule (docs/bad-input.md, "Outputs"), command by command: one row per command that
// writes, each checked the same way. A foreign file at the target is kept byte for byte and the
// command exits 1 naming it; the same command run again replaces its own output; --overwrite
// replaces a foreign file; an input of the run as the output is refused even with --overwrite;
// a symbolic link at the target (or as the output folder) is refused, its destination untouched;
// on a full disk the command exits 1 saying so, its previous output kept whole. The table is
// complete by construction: every subcommand of `depth-hints --help` is a row or is listed as
// writing nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <set>
#include <sstream>

#include "cli_support.h"
#include "small_disk.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

using testing::kSmallJob;
using testing::RunDepthHints;

// The commands that write no file (they print only).
const std::set<std::string> kWriteNothing = {"verify", "evaluate"};

// What every row starts from: a sample KITTI tree, its split list and a store of it.
struct Inputs {
  fs::path dir, kitti, split, store;
};

Inputs MakeInputs(const std::string& name) {
  Inputs inputs;
  inputs.dir = testing::MakeScratchDir("output_rule_" + name);
  inputs.kitti = inputs.dir / "kitti";
  inputs.split = inputs.kitti / "split.txt";
  inputs.store = inputs.dir / "store.h5";
  EXPECT_TRUE(testing::MakeSampleStore(inputs.dir));
  return inputs;
}

std::string ReadText(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), {}};
}

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// Fills the file system of `dir` to the last byte with DIR/filler.
void FillDisk(const fs::path& dir) {
  std::FILE* filler = std::fopen((dir / "filler").c_str(), "wb");
  ASSERT_NE(filler, nullptr);
  const std::string block(1 << 20, 'x');
  for (size_t size = block.size(); size > 0; size /= 2) {
    while (std::fwrite(block.data(), 1, size, filler) == size && std::fflush(filler) == 0) {
    }
    std::clearerr(filler);
  }
  std::fclose(filler);
}

// The temporaries the output rule writes (".NAME.PID-N.partial") anywhere under `dir`.
std::vector<fs::path> OutputTemporaries(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 9 && name[0] == '.' && name.substr(name.size() - 8) == ".partial") {
      found.push_back(entry.path());
    }
  }
  return found;
}

ino_t Inode(const fs::path& path) {
  struct stat status {};
  return lstat(path.c_str(), &status) == 0 ? status.st_ino : 0;
}

// One command that writes. `out` is the --out of the command line: a file, or a folder when
// `file_in_folder` names the file of it the checks look at.
struct Row {
  std::string command;
  std::string name;      // of the test: the command, or the command and what the row checks
  std::string out_name;  // the target's name; empty: "out" for a folder, else "out.file"
  std::function<std::string(const Inputs&, const fs::path& out)> line;
  std::string file_in_folder;  // empty: `out` is the file
  // An input of the run to give as the output file (hard-linked in for folder outputs); empty:
  // the command reads no file that could be its output.
  std::function<fs::path(const Inputs&)> input;
  std::string again;                       // added to the second run over its own output
  std::string overwrite = " --overwrite";  // the flag that replaces a foreign output
  bool needs_trainer = false;
  // Extra preparation (a checkpoint for predict, shards for merge).
  std::function<void(const Inputs&)> prepare;
};

// A row without extras (see Row for the fields set after).
Row MakeRow(const std::string& command,
            std::function<std::string(const Inputs&, const fs::path&)> line,
            const std::string& file_in_folder, std::function<fs::path(const Inputs&)> input) {
  Row row;
  row.command = command;
  row.name = command;
  row.line = std::move(line);
  row.file_in_folder = file_in_folder;
  row.input = std::move(input);
  return row;
}

std::vector<Row> Table() {
  const auto sample_inputs = [](const Inputs& in) { return testing::SampleInputs(in.kitti); };
  std::vector<Row> rows;
  rows.push_back(MakeRow(
      "generate",
      [=](const Inputs& in, const fs::path& out) {
        // `out` is the summary JSON of the store beside it.
        const fs::path store = fs::path(out).replace_extension("").replace_extension(".h5");
        return "generate" + sample_inputs(in) + kSmallJob + " --restart --out " + store.string();
      },
      "", [](const Inputs& in) { return in.split; }));
  rows.back().out_name = "out.summary.json";
  // --skip-missing's list of the lines left out, beside the store (its split lists a frame that
  // is not there).
  rows.push_back(rows.back());
  rows.back().name = "generate_skipped_list";
  rows.back().out_name = "out.skipped.txt";
  const std::function<std::string(const Inputs&, const fs::path&)> generate = rows.back().line;
  rows.back().line = [=](const Inputs& in, const fs::path& out) {
    return generate(in, out) + " --skip-missing";
  };
  rows.back().prepare = [](const Inputs& in) {
    std::ofstream(in.split, std::ios::app) << "2000_01_01/2000_01_01_drive_0001_sync 99 l\n";
  };
  rows.push_back(MakeRow(
      "merge",
      [](const Inputs& in, const fs::path& out) {
        return "merge --out " + out.string() + " " + (in.dir / "sharded.shard-0-of-2.h5").string() +
               " " + (in.dir / "sharded.shard-1-of-2.h5").string();
      },
      "", [](const Inputs& in) { return in.dir / "sharded.shard-0-of-2.h5"; }));
  rows.back().prepare = [=](const Inputs& in) {
    std::string output;
    for (const char* shard : {"0/2", "1/2"}) {
      ASSERT_EQ(RunDepthHints("generate" + sample_inputs(in) + kSmallJob + " --out " +
                                  (in.dir / "sharded.h5").string() + " --shard " + shard,
                              &output),
                0)
          << output;
    }
  };
  rows.push_back(MakeRow(
      "split",
      [](const Inputs& in, const fs::path& out) {
        return "split --kitti-root " + in.kitti.string() + " --out " + out.string();
      },
      "", nullptr));
  rows.back().again = " --overwrite";  // a plain text list records no job: kept unless told
  rows.push_back(MakeRow(
      "export",
      [](const Inputs& in, const fs::path& out) {
        return "export " + in.store.string() + " " + out.string();
      },
      "2000_01_01/2000_01_01_drive_0001_sync/image_02/0000000000.npy",
      [](const Inputs& in) { return in.store; }));
  rows.push_back(MakeRow(
      "export",
      [](const Inputs& in, const fs::path& out) {
        return "export --format png16 " + in.store.string() + " " + out.string();
      },
      "2000_01_01/2000_01_01_drive_0001_sync/image_02/0000000000.png",
      [](const Inputs& in) { return in.store; }));
  rows.back().name = "export_png16";
  rows.push_back(MakeRow(
      "picture",
      [](const Inputs& in, const fs::path& out) {
        return "picture " + in.store.string() + " --out " + out.string();
      },
      "", [](const Inputs& in) { return in.store; }));
  rows.push_back(MakeRow(
      "inspect",
      [](const Inputs& in, const fs::path& out) {
        return "inspect " + in.store.string() + " --quiet --worst 1 --pictures " + out.string();
      },
      "index.html", [](const Inputs& in) { return in.store; }));
  rows.push_back(MakeRow(
      "sample",
      [](const Inputs&, const fs::path& out) {
        return "sample --frames 1 --width 64 --height 24 --out " + out.string();
      },
      "split.txt", nullptr));
  rows.push_back(MakeRow(
      "bench",
      [=](const Inputs& in, const fs::path& out) {
        return "bench" + sample_inputs(in) +
               " --size 320x96 --max-images 1 --threads 2 --scratch " + out.string();
      },
      "bench_split.txt", [](const Inputs& in) { return in.split; }));
  const auto train_line = [=](const Inputs& in, const fs::path& out) {
    return "train" + sample_inputs(in) + " --loss photometric --size 64x64 --batch 1 " +
           "--max-steps 1 --threads 2 --quiet --out " + out.string();
  };
  // train replaces a run only when told to start afresh (--restart); it has no --overwrite.
  rows.push_back(MakeRow("train", train_line, "train_summary.json",
                         [](const Inputs& in) { return in.split; }));
  rows.back().again = " --restart";
  rows.back().overwrite = " --restart";
  rows.back().needs_trainer = true;
  rows.push_back(MakeRow(
      "predict",
      [](const Inputs& in, const fs::path& out) {
        return "predict --checkpoint " + (in.dir / "run" / "last.pt").string() + " --input " +
               (in.dir / "input.png").string() + " --out " + out.string();
      },
      "input.png", [](const Inputs& in) { return in.dir / "input.png"; }));
  rows.back().needs_trainer = true;
  rows.back().prepare = [=](const Inputs& in) {
    std::string output;
    ASSERT_EQ(RunDepthHints(train_line(in, in.dir / "run"), &output), 0) << output;
    fs::copy_file(in.kitti / "2000_01_01/2000_01_01_drive_0001_sync/image_02/data/0000000000.png",
                  in.dir / "input.png");
  };
  return rows;
}

// The subcommands a --help lists (the lines under its "Subcommands:" heading).
std::set<std::string> ListedCommands(const std::string& help) {
  std::set<std::string> commands;
  std::istringstream lines(help);
  std::string line;
  bool listing = false;
  while (std::getline(lines, line)) {
    std::string lower = line;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.rfind("subcommands:", 0) == 0) {
      listing = true;
      continue;
    }
    if (!listing) continue;
    if (line.empty() || line[0] != ' ') break;
    std::istringstream words(line);
    std::string name;
    words >> name;
    if (!name.empty()) commands.insert(name);
  }
  return commands;
}

TEST(OutputRule, EveryCommandIsARowOrWritesNothing) {
  std::string help;
  ASSERT_EQ(RunDepthHints("--help", &help), 0) << help;
  const std::set<std::string> listed = ListedCommands(help);
  ASSERT_GE(listed.size(), 10u) << "no subcommand listing found in:\n" << help;
  std::set<std::string> in_table;
  for (const Row& row : Table()) in_table.insert(row.command);
  for (const std::string& command : listed) {
    EXPECT_TRUE(in_table.count(command) || kWriteNothing.count(command))
        << "'" << command << "' is in depth-hints --help but neither a row of the output-rule "
        << "table nor listed as writing nothing: add it";
  }
  if (testing::TrainerBuilt()) {
    std::string trainer_help;
    const std::string trainer =
        (fs::path(testing::DepthHintsBinary()).parent_path() / "depth-hints-train").string();
    ASSERT_EQ(testing::RunShell(trainer + " --help", &trainer_help), 0) << trainer_help;
    for (const std::string& command : ListedCommands(trainer_help)) {
      EXPECT_TRUE(in_table.count(command) || kWriteNothing.count(command))
          << "the trainer's '" << command << "' is not in the output-rule table";
    }
  }
}

class OutputRuleRow : public ::testing::TestWithParam<Row> {};

TEST_P(OutputRuleRow, KeepsForeignFilesInputsAndLinks) {
  const Row& row = GetParam();
  if (row.needs_trainer && !testing::TrainerBuilt()) {
    GTEST_SKIP() << "depth-hints-train is not built (no LibTorch): " << row.command
                 << " cannot run";
  }
  const Inputs in = MakeInputs(row.name);
  if (row.prepare) row.prepare(in);
  if (::testing::Test::HasFatalFailure()) return;
  const bool folder = !row.file_in_folder.empty();
  const auto target_of = [&](const fs::path& out) {
    return folder ? out / row.file_in_folder : out;
  };
  const fs::path out_name = !row.out_name.empty() ? fs::path(row.out_name)
                            : folder              ? fs::path("out")
                                                  : fs::path("out.file");
  std::string output;
  const std::string foreign = "a file depth-hints did not write\n";

  {
    SCOPED_TRACE("a foreign file at the target is kept, the command exits 1 naming it");
    const fs::path out = in.dir / "foreign" / out_name;
    WriteText(target_of(out), foreign);
    EXPECT_EQ(RunDepthHints(row.line(in, out), &output), 1) << output;
    EXPECT_NE(output.find((folder ? out : target_of(out)).string()), std::string::npos) << output;
    EXPECT_EQ(ReadText(target_of(out)), foreign);
  }
  {
    SCOPED_TRACE("the same command run again replaces its own output");
    const fs::path out = in.dir / "own" / out_name;
    fs::create_directories(out.parent_path());
    ASSERT_EQ(RunDepthHints(row.line(in, out), &output), 0) << output;
    const ino_t first = Inode(target_of(out));
    ASSERT_NE(first, 0u) << target_of(out) << " was not written:\n" << output;
    EXPECT_EQ(RunDepthHints(row.line(in, out) + row.again, &output), 0) << output;
    EXPECT_NE(Inode(target_of(out)), first) << "not written again (in place?):\n" << output;
  }
  {
    SCOPED_TRACE("--overwrite replaces a foreign file");
    const fs::path out = in.dir / "overwrite" / out_name;
    WriteText(target_of(out), foreign);
    EXPECT_EQ(RunDepthHints(row.line(in, out) + row.overwrite, &output), 0) << output;
    EXPECT_NE(ReadText(target_of(out)), foreign);
  }
  if (row.input) {
    SCOPED_TRACE("an input of the run as the output is refused, even with --overwrite");
    const fs::path input = row.input(in);
    const std::string before = ReadText(input);
    fs::path out = input;
    if (folder || row.command == "generate") {
      out = in.dir / "input" / out_name;
      fs::create_directories(target_of(out).parent_path());
      fs::create_hard_link(input, target_of(out));
    }
    EXPECT_EQ(RunDepthHints(row.line(in, out) + row.overwrite, &output), 1) << output;
    EXPECT_NE(output.find(target_of(out).string()), std::string::npos) << output;
    EXPECT_TRUE(ReadText(input) == before) << input << " was written over";
  }
  {
    SCOPED_TRACE("a symbolic link at the target is refused, its destination untouched");
    const fs::path victim = in.dir / "victim";
    const fs::path out = in.dir / "link" / out_name;
    fs::create_directories(out.parent_path());
    if (folder) {
      fs::create_directories(victim);
      fs::create_directory_symlink(victim, out);
    } else {
      WriteText(victim, foreign);
      fs::create_symlink(victim, out);
    }
    EXPECT_EQ(RunDepthHints(row.line(in, out) + row.overwrite, &output), 1) << output;
    EXPECT_NE(output.find("symbolic link"), std::string::npos) << output;
    EXPECT_TRUE(fs::is_symlink(out));
    if (folder) {
      EXPECT_TRUE(fs::is_empty(victim)) << "written through the link";
    } else {
      EXPECT_EQ(ReadText(victim), foreign);
    }
  }
  {
    SCOPED_TRACE("on a full disk the command exits 1 saying so; its previous output is kept");
    const fs::path disk = in.dir / "disk";
    fs::create_directories(disk);
    testing::SmallDisk small(disk, "400m");
    if (!small.mounted()) {
      std::cout << "not checked on a full disk: cannot mount a tmpfs (" << small.error()
                << "; needs root or CAP_SYS_ADMIN)\n";
      return;
    }
    const fs::path out = disk / out_name;
    ASSERT_EQ(RunDepthHints(row.line(in, out), &output), 0) << output;
    const std::string before = ReadText(target_of(out));
    FillDisk(disk);
    EXPECT_EQ(RunDepthHints(row.line(in, out) + row.again, &output), 1) << output;
    std::string lower = output;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    EXPECT_NE(lower.find("no space left on device"), std::string::npos) << output;
    EXPECT_TRUE(ReadText(target_of(out)) == before) << target_of(out) << " changed:\n" << output;
    EXPECT_EQ(OutputTemporaries(disk), std::vector<fs::path>{}) << output;
  }
}

INSTANTIATE_TEST_SUITE_P(Commands, OutputRuleRow, ::testing::ValuesIn(Table()),
                         [](const ::testing::TestParamInfo<Row>& info) { return info.param.name; });

}  // namespace
}  // namespace depth_hints
