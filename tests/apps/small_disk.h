// A size-limited tmpfs mounted on a folder for a test's lifetime, to run a writer out of disk
// space (ENOSPC). Mounting needs root or CAP_SYS_ADMIN: a test skips, saying so, when it fails.
#pragma once

#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

namespace depth_hints::testing {

class SmallDisk {
 public:
  // `size` as tmpfs takes it: "1200k", "64m".
  explicit SmallDisk(const std::filesystem::path& dir, const std::string& size = "1200k")
      : dir_(dir) {
    mounted_ = mount("depth_hints_test", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
    if (!mounted_) error_ = std::strerror(errno);
  }
  ~SmallDisk() {
    if (mounted_) umount2(dir_.c_str(), MNT_DETACH);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }
  bool Resize(const std::string& size) {
    return mount("depth_hints_test", dir_.c_str(), "tmpfs", MS_REMOUNT, ("size=" + size).c_str()) ==
           0;
  }

 private:
  std::filesystem::path dir_;
  bool mounted_ = false;
  std::string error_;
};

}  // namespace depth_hints::testing
