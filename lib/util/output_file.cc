#include "util/output_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& path, const std::string& what, int error) {
  throw OutputError(fmt::format("{}: {}: {}", path, what, std::strerror(error)));
}

// The folder and the file name of `path` ("." for a bare name).
std::pair<std::string, std::string> SplitPath(const std::string& path) {
  const fs::path p(path);
  const std::string folder = p.parent_path().string();
  return {folder.empty() ? "." : folder, p.filename().string()};
}

// Opens `folder` without following a symbolic link at its last component.
int OpenFolder(const std::string& folder, const std::string& for_path) {
  const int fd = open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) return fd;
  const int error = errno;
  struct stat status {};
  if ((error == ELOOP || error == ENOTDIR) && lstat(folder.c_str(), &status) == 0 &&
      S_ISLNK(status.st_mode)) {
    throw OutputError(fmt::format(
        "{}: its folder {} is a symbolic link, which is not followed for writing: give the "
        "folder it points to",
        for_path, folder));
  }
  Fail(for_path, fmt::format("cannot open its folder {}", folder), error);
}

class FolderHandle {
 public:
  FolderHandle(const std::string& folder, const std::string& for_path)
      : fd_(OpenFolder(folder, for_path)) {}
  ~FolderHandle() { close(fd_); }
  FolderHandle(const FolderHandle&) = delete;
  FolderHandle& operator=(const FolderHandle&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_;
};

void SyncFolder(int folder, const std::string& path) {
  if (fsync(folder) != 0) Fail(path, "cannot sync its folder", errno);
}

// Checks the entry `name` of the open folder against the rule (see CheckOutputTarget).
void CheckEntry(int folder, const std::string& name, const std::string& path,
                const OutputRule& rule) {
  if (name.empty() || name == "." || name == "..") {
    throw OutputError(fmt::format(
        "{} names a folder: give the path of the file to write; nothing was written", path));
  }
  struct stat status {};
  if (fstatat(folder, name.c_str(), &status, AT_SYMLINK_NOFOLLOW) != 0) {
    if (errno == ENOENT) return;
    Fail(path, "cannot look at the file to write", errno);
  }
  if (S_ISLNK(status.st_mode)) {
    throw OutputError(fmt::format(
        "{} is a symbolic link: it is not followed nor replaced; give another path or remove "
        "the link; nothing was written",
        path));
  }
  if (S_ISDIR(status.st_mode)) {
    throw OutputError(fmt::format(
        "{} is a folder: give the path of the file to write; nothing was written", path));
  }
  if (rule.inputs != nullptr) {
    if (const std::string* input = rule.inputs->Find(path)) {
      throw OutputError(fmt::format(
          "{} is {}: an input of this run is never written over, not even with --overwrite; "
          "give another path; nothing was written",
          path, *input));
    }
  }
  if (rule.overwrite) return;
  if (S_ISREG(status.st_mode) && rule.made_for_job && rule.made_for_job(path)) return;
  throw OutputError(fmt::format(
      "{} exists and was not made by depth-hints for this job ({}): it is kept as it is; remove "
      "it, give another path, or give --overwrite to replace it",
      path, rule.job));
}

std::string TemporaryName(const std::string& name) {
  static std::atomic<unsigned> counter{0};
  return fmt::format(".{}.{}-{}.partial", name, getpid(), counter++);
}

}  // namespace

std::string JobIdentity(const std::string& command, const std::string& primary_input) {
  if (primary_input.empty()) return command;
  std::error_code error;
  fs::path absolute = fs::absolute(primary_input, error);
  if (error) absolute = primary_input;
  return fmt::format("{} of {}", command, absolute.lexically_normal().string());
}

void FileSet::Add(const std::string& path, const std::string& what) {
  struct stat status {};
  if (path.empty() || stat(path.c_str(), &status) != 0) return;
  files_.emplace(std::make_pair(status.st_dev, status.st_ino), what);
}

const std::string* FileSet::Find(const std::string& path) const {
  struct stat status {};
  if (path.empty() || stat(path.c_str(), &status) != 0) return nullptr;
  const auto found = files_.find({status.st_dev, status.st_ino});
  return found == files_.end() ? nullptr : &found->second;
}

void CheckOutputTarget(const std::string& path, const OutputRule& rule) {
  const auto [folder, name] = SplitPath(path);
  const FolderHandle handle(folder, path);
  CheckEntry(handle.fd(), name, path, rule);
}

OutputFile::OutputFile(const std::string& path, const OutputRule& rule) : path_(path) {
  std::string folder;
  std::tie(folder, name_) = SplitPath(path);
  folder_ = OpenFolder(folder, path);
  try {
    CheckEntry(folder_, name_, path, rule);
    temporary_name_ = TemporaryName(name_);
    file_ = openat(folder_, temporary_name_.c_str(),
                   O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (file_ < 0) Fail(path, "cannot create a temporary file beside it", errno);
  } catch (...) {
    close(folder_);
    throw;
  }
}

OutputFile::~OutputFile() {
  if (file_ >= 0) close(file_);
  if (!committed_ && !temporary_name_.empty()) unlinkat(folder_, temporary_name_.c_str(), 0);
  close(folder_);
}

void OutputFile::Write(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t written = write(file_, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      Fail(path_, "cannot write", errno);
    }
    bytes.remove_prefix(static_cast<size_t>(written));
  }
}

void OutputFile::Commit() {
  if (fsync(file_) != 0) Fail(path_, "cannot write (sync)", errno);
  const int status = close(file_);
  file_ = -1;
  if (status != 0) Fail(path_, "cannot write (close)", errno);
  if (renameat(folder_, temporary_name_.c_str(), folder_, name_.c_str()) != 0) {
    Fail(path_, "cannot rename the temporary file into place", errno);
  }
  committed_ = true;
  SyncFolder(folder_, path_);
}

void WriteOutputFile(const std::string& path, std::string_view bytes, const OutputRule& rule) {
  OutputFile file(path, rule);
  file.Write(bytes);
  file.Commit();
}

void PublishFile(const std::string& temporary, const std::string& final_path) {
  const auto [folder, name] = SplitPath(final_path);
  const auto [temporary_folder, temporary_name] = SplitPath(temporary);
  if (fs::path(folder).lexically_normal() != fs::path(temporary_folder).lexically_normal()) {
    throw OutputError(
        fmt::format("{}: its temporary {} is not in the same folder", final_path, temporary));
  }
  const FolderHandle handle(folder, final_path);
  const int file = openat(handle.fd(), temporary_name.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (file < 0) Fail(temporary, "cannot open to sync", errno);
  const int status = fsync(file);
  const int error = errno;
  close(file);
  if (status != 0) Fail(temporary, "cannot sync", error);
  if (renameat(handle.fd(), temporary_name.c_str(), handle.fd(), name.c_str()) != 0) {
    Fail(final_path, fmt::format("cannot rename {} to it", temporary), errno);
  }
  SyncFolder(handle.fd(), final_path);
}

void ClaimOutputFolder(const std::string& given, const std::string& job, bool overwrite) {
  // "dir/" would make lstat and open follow a link at dir.
  std::string folder = given;
  while (folder.size() > 1 && folder.back() == '/') folder.pop_back();
  std::error_code error;
  const fs::path path(folder);
  struct stat status {};
  if (lstat(folder.c_str(), &status) == 0 && S_ISLNK(status.st_mode)) {
    throw OutputError(fmt::format(
        "{} is a symbolic link, which is not followed for writing: give the folder it points "
        "to; nothing was written",
        folder));
  }
  fs::create_directories(path, error);
  if (error) {
    throw OutputError(fmt::format("{}: cannot create the folder: {}", folder, error.message()));
  }
  const std::string marker = (path / kOutputMarkerName).string();
  const std::string line = job + "\n";
  const FolderHandle handle(folder, marker);
  std::string recorded;
  bool empty = true;
  std::string first_entry;
  {
    const int fd = dup(handle.fd());
    DIR* listing = fd < 0 ? nullptr : fdopendir(fd);
    if (listing == nullptr) Fail(folder, "cannot list the folder", errno);
    while (const dirent* entry = readdir(listing)) {
      const std::string name = entry->d_name;
      if (name == "." || name == "..") continue;
      if (name != kOutputMarkerName && first_entry.empty()) first_entry = name;
      empty = false;
    }
    closedir(listing);
  }
  const int fd = openat(handle.fd(), kOutputMarkerName, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) {
    char buffer[4096];
    const ssize_t size = read(fd, buffer, sizeof buffer);
    close(fd);
    if (size > 0) recorded.assign(buffer, static_cast<size_t>(size));
  }
  if (recorded == line) return;
  if (!empty && !overwrite) {
    throw OutputError(fmt::format(
        "{} holds files depth-hints did not write for this job ({}){}: they are kept as they "
        "are; give an empty or new folder, or --overwrite to write into it anyway",
        folder, job,
        recorded.empty() ? fmt::format(", e.g. {}", first_entry)
                         : fmt::format(": its {} says '{}'", kOutputMarkerName,
                                       recorded.substr(0, recorded.find('\n')))));
  }
  OutputRule rule;
  rule.job = job;
  rule.overwrite = true;
  WriteOutputFile(marker, line, rule);
}

}  // namespace depth_hints
