#include "test_support.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <vector>

namespace depth_hints::testing {
namespace {

// Scratch folders are removed when the test that made them passes, or, made outside a test (a
// suite's SetUpTestSuite), when their suite passes.
class ScratchCleanup : public ::testing::EmptyTestEventListener {
 public:
  static ScratchCleanup& Instance() {
    static ScratchCleanup* instance = [] {
      auto* listener = new ScratchCleanup;  // owned by gtest's listener list
      ::testing::UnitTest::GetInstance()->listeners().Append(listener);
      return listener;
    }();
    return *instance;
  }

  void Add(const std::filesystem::path& dir) {
    std::lock_guard<std::mutex> lock(mutex_);
    (in_test_ ? test_dirs_ : suite_dirs_).push_back(dir);
  }

  void OnTestStart(const ::testing::TestInfo&) override {
    std::lock_guard<std::mutex> lock(mutex_);
    in_test_ = true;
  }
  void OnTestEnd(const ::testing::TestInfo& test) override {
    std::lock_guard<std::mutex> lock(mutex_);
    in_test_ = false;
    RemoveIf(test.result()->Passed(), &test_dirs_);
  }
  void OnTestSuiteEnd(const ::testing::TestSuite& suite) override {
    std::lock_guard<std::mutex> lock(mutex_);
    RemoveIf(suite.Passed(), &suite_dirs_);
  }

 private:
  static void RemoveIf(bool passed, std::vector<std::filesystem::path>* dirs) {
    for (const std::filesystem::path& dir : *dirs) {
      std::error_code ignored;  // a folder a test removed itself is no error
      if (passed) std::filesystem::remove_all(dir, ignored);
    }
    dirs->clear();
  }

  std::mutex mutex_;
  bool in_test_ = false;
  std::vector<std::filesystem::path> test_dirs_, suite_dirs_;
};

}  // namespace

std::filesystem::path SharedDir() { return std::filesystem::path(DEPTH_HINTS_SHARED_DIR); }

bool HasSharedDir() { return std::filesystem::is_directory(SharedDir() / "data" / "kitti_raw"); }

std::filesystem::path MakeScratchDir(const std::string& name) {
  static std::atomic<int> counter{0};
  const auto dir =
      std::filesystem::temp_directory_path() / ("depth_hints_test_" + std::to_string(getpid()) +
                                                "_" + std::to_string(counter++) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ScratchCleanup::Instance().Add(dir);
  return dir;
}

int RunShell(const std::string& command, std::string* output) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buffer;
  output->clear();
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output->append(buffer.data(), n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string DepthHintsBinary() { return DEPTH_HINTS_BINARY; }

std::string SystemPython() { return DEPTH_HINTS_SYSTEM_PYTHON; }

namespace {

uint32_t Crc32(const std::string& bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (const char c : bytes) {
    crc ^= static_cast<uint8_t>(c);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string BigEndian(uint32_t value) {
  return {static_cast<char>(value >> 24), static_cast<char>(value >> 16),
          static_cast<char>(value >> 8), static_cast<char>(value)};
}

std::string PngChunk(const std::string& type, const std::string& data) {
  return BigEndian(static_cast<uint32_t>(data.size())) + type + data +
         BigEndian(Crc32(type + data));
}

}  // namespace

std::string PngDeclaringSize(uint32_t width, uint32_t height) {
  const std::string header =
      BigEndian(width) + BigEndian(height) + std::string("\x08\x02\x00\x00\x00", 5);
  // One filtered row of zeros in a zlib stream of stored blocks.
  const std::string row(1 + 3 * static_cast<size_t>(std::min<uint32_t>(width, 20000)), '\0');
  std::string zlib = "\x78\x01";
  for (size_t start = 0; start < row.size(); start += 65535) {
    const size_t length = std::min<size_t>(65535, row.size() - start);
    zlib += static_cast<char>(start + length == row.size() ? 1 : 0);
    zlib += static_cast<char>(length & 0xFF);
    zlib += static_cast<char>(length >> 8);
    zlib += static_cast<char>(~length & 0xFF);
    zlib += static_cast<char>((~length >> 8) & 0xFF);
    zlib += row.substr(start, length);
  }
  uint32_t a = 1, b = 0;  // Adler-32 of the row
  for (const char c : row) {
    a = (a + static_cast<uint8_t>(c)) % 65521;
    b = (b + a) % 65521;
  }
  zlib += BigEndian((b << 16) | a);
  return std::string("\x89PNG\r\n\x1a\n", 8) + PngChunk("IHDR", header) + PngChunk("IDAT", zlib) +
         PngChunk("IEND", "");
}

}  // namespace depth_hints::testing
