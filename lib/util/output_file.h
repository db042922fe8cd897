// The output rule, once, for every file any command writes: a path is written only as a
// temporary in its own folder (O_EXCL, O_NOFOLLOW), synced and renamed into place, the folder
// synced; an existing file there is replaced only when this tool made it for the same job or with
// --overwrite, never when it is a file this run reads (device + inode), never through a symbolic
// link (neither the target nor its folder is followed). On any error the previous file is kept,
// the temporary removed, and OutputError names the file and the reason.
//
// A job is the command and the identity of its primary input (JobIdentity: "picture of
// /abs/store.h5"); each format records it where it can (HDF5 attributes, a JSON field, a PNG tEXt
// chunk, a marker file in a folder the command owns: ClaimOutputFolder).
#pragma once

#include <sys/types.h>

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace depth_hints {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<command> of <absolute path of primary input>"; `primary_input` empty: the command alone.
std::string JobIdentity(const std::string& command, const std::string& primary_input);

// Files known as files (device and inode), so that hard links and any spelling of a path are one
// entry. A path that does not exist is not added.
class FileSet {
 public:
  void Add(const std::string& path, const std::string& what);
  // What the file at `path` was added as ("the store x.h5"), or nullptr.
  const std::string* Find(const std::string& path) const;
  bool empty() const { return files_.empty(); }

 private:
  std::map<std::pair<dev_t, ino_t>, std::string> files_;
};

// How an existing file at an output path is treated.
struct OutputRule {
  std::string job;         // JobIdentity of this run, for messages
  bool overwrite = false;  // --overwrite: also replace a file this tool did not make for the job
  const FileSet* inputs = nullptr;  // files this run reads: never replaced, even with overwrite
  // True when the existing regular file at the path was made by this tool for `job`.
  std::function<bool(const std::string& path)> made_for_job;
};

// Throws OutputError, changing nothing, when `path` may not be written under `rule`: its folder
// or itself is a symbolic link, it is a folder or an input, or it exists and is not this job's.
void CheckOutputTarget(const std::string& path, const OutputRule& rule);

// A new file written to a temporary beside `path` and renamed over it by Commit(); destroyed
// without Commit() (an error, an exception), the temporary is removed and `path` is untouched.
class OutputFile {
 public:
  OutputFile(const std::string& path, const OutputRule& rule);  // CheckOutputTarget first
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void Write(std::string_view bytes);  // throws OutputError naming `path` (ENOSPC, EIO, ...)
  void Commit();                       // fsync, rename into place, fsync of the folder

 private:
  std::string path_, name_, temporary_name_;
  int folder_ = -1, file_ = -1;
  bool committed_ = false;
};

// Writes `bytes` to `path` under `rule` (OutputFile).
void WriteOutputFile(const std::string& path, std::string_view bytes, const OutputRule& rule);

// For files a library writes by name (HDF5, LibTorch): makes `temporary` durable and renames it to
// `final_path` in the same folder (no symbolic link followed), then syncs the folder. Throws
// OutputError naming the file and the reason.
void PublishFile(const std::string& temporary, const std::string& final_path);

// The marker file that records the job of a folder a command owns (export, sample, inspect
// --pictures, predict).
inline constexpr char kOutputMarkerName[] = ".depth-hints-job";

// Makes folder `given` (created when missing, not through a symbolic link) this job's: accepted
// when it is new or empty, holds this job's marker, or `overwrite` is set; then the marker is
// written. Throws OutputError naming the folder and what is in it otherwise; nothing is changed.
void ClaimOutputFolder(const std::string& given, const std::string& job, bool overwrite);

}  // namespace depth_hints
