// Helpers shared by the tests: where ../shared is, scratch folders, running the CLI and Python.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>

namespace depth_hints::testing {

// ../shared beside the project root (read-only data; absent on some machines).
std::filesystem::path SharedDir();
bool HasSharedDir();
// A fresh, empty folder under the system temp dir, unique per call. Removed when the test that
// made it passes; kept, to look at, when it fails.
std::filesystem::path MakeScratchDir(const std::string& name);
// Runs a shell command; returns its exit status and puts stdout+stderr in *output.
int RunShell(const std::string& command, std::string* output);
// The built depth-hints binary and Debian's python3 (which sees python3-pil/h5py/numpy).
std::string DepthHintsBinary();
// A valid PNG (8-bit RGB, correct CRCs) whose header declares width x height pixels but whose
// data holds only the first row: what a decompression bomb looks like to a decoder.
std::string PngDeclaringSize(uint32_t width, uint32_t height);
std::string SystemPython();

}  // namespace depth_hints::testing

// Skips the current test, saying why, when ../shared is not beside the project.
#define DEPTH_HINTS_REQUIRE_SHARED()                                                   \
  do {                                                                                 \
    if (!::depth_hints::testing::HasSharedDir())                                       \
      GTEST_SKIP() << "../shared not found at " << ::depth_hints::testing::SharedDir() \
                   << ": this test reads real KITTI data from there";                  \
  } while (0)
