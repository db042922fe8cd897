#include "store/hint_journal.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>

#include "util/output_file.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the journal stores numbers as in memory");

namespace depth_hints {
namespace {

// File: kFileMagic, u32 job length, job text, u32 CRC-32 of the job text; then entries.
// Entry: u32 kEntryMagic, u32 payload length, u32 CRC-32 of the payload, payload:
//   u64 row, i32 source width, i32 source height, f32 coverage, i32 hint width, i32 hint height,
//   u32 image text length, u32 disparity chunk length, u32 setting chunk length, then the image
//   text, both chunks and the confidence chunk, if any (the rest of the payload).
constexpr char kFileMagic[] = "DHJOURNAL1\n";
constexpr size_t kFileMagicSize = sizeof(kFileMagic) - 1;
constexpr uint32_t kEntryMagic = 0x454a4844;  // "DHJE"
constexpr size_t kEntryHeadSize = 12;
constexpr size_t kPayloadFixedSize = 8 + 4 * 8;

uint32_t Crc32(const void* data, size_t size) {
  return static_cast<uint32_t>(crc32(0L, static_cast<const Bytef*>(data), static_cast<uInt>(size)));
}

template <typename T>
void Put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(value));
}

template <typename T>
T Get(const char*& in) {
  T value;
  std::memcpy(&value, in, sizeof(value));
  in += sizeof(value);
  return value;
}

[[noreturn]] void FailSystem(const std::string& path, const std::string& what, int error) {
  throw StoreError(path, fmt::format("{}: {}", what, std::strerror(error)));
}

// Reads exactly `size` bytes at `offset`; false when the file ends before.
bool ReadAt(int fd, uint64_t offset, void* data, size_t size, const std::string& path) {
  auto* out = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = pread(fd, out, size, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) FailSystem(path, "cannot read the journal", errno);
    if (n == 0) return false;
    out += n;
    offset += static_cast<uint64_t>(n);
    size -= static_cast<size_t>(n);
  }
  return true;
}

// Writes all of `bytes` at `offset`; returns 0 or the errno of the failure.
int WriteAt(int fd, uint64_t offset, const std::string& bytes) {
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = pwrite(fd, bytes.data() + written, bytes.size() - written,
                             static_cast<off_t>(offset + written));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return ENOSPC;
    written += static_cast<size_t>(n);
  }
  return 0;
}

std::string FileHeader(const std::string& job) {
  std::string header(kFileMagic, kFileMagicSize);
  Put<uint32_t>(header, static_cast<uint32_t>(job.size()));
  header += job;
  Put<uint32_t>(header, Crc32(job.data(), job.size()));
  return header;
}

// Reads the job text of an open journal and the offset of its first entry.
// The size of the open file; 0 when it cannot be told (then every read below fails).
uint64_t FileSize(int fd) {
  struct stat status {};
  return fstat(fd, &status) == 0 && status.st_size > 0 ? static_cast<uint64_t>(status.st_size) : 0;
}

std::string ReadHeader(int fd, const std::string& path, uint64_t* entries_offset) {
  char magic[kFileMagicSize];
  uint32_t job_size = 0;
  if (!ReadAt(fd, 0, magic, kFileMagicSize, path) ||
      std::memcmp(magic, kFileMagic, kFileMagicSize) != 0 ||
      !ReadAt(fd, kFileMagicSize, &job_size, sizeof(job_size), path)) {
    throw StoreError(path, "not a depth-hints journal");
  }
  if (uint64_t{kFileMagicSize} + 4 + job_size + 4 > FileSize(fd)) {  // before allocating it
    throw StoreError(path, "not a depth-hints journal (damaged header)");
  }
  std::string job(job_size, '\0');
  uint32_t crc = 0;
  if (!ReadAt(fd, kFileMagicSize + 4, job.data(), job.size(), path) ||
      !ReadAt(fd, kFileMagicSize + 4 + job.size(), &crc, sizeof(crc), path) ||
      crc != Crc32(job.data(), job.size())) {
    throw StoreError(path, "not a depth-hints journal (damaged header)");
  }
  *entries_offset = kFileMagicSize + 4 + job.size() + 4;
  return job;
}

int OpenJournal(const std::string& path, int mode) {
  const int fd = open(path.c_str(), mode | O_CLOEXEC);
  if (fd < 0) FailSystem(path, "cannot open the journal", errno);
  return fd;
}

// Creates the journal under a temporary name and renames it into place, so that a journal
// either does not exist or has a whole header.
void CreateJournal(const std::string& path, const std::string& job) {
  const std::string temporary = path + ".new";
  const int fd = open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) FailSystem(temporary, "cannot create the journal", errno);
  const int error = WriteAt(fd, 0, FileHeader(job));
  const int sync_error = error == 0 && fdatasync(fd) != 0 ? errno : 0;
  close(fd);
  if (error != 0 || sync_error != 0) {
    unlink(temporary.c_str());
    FailSystem(temporary, "cannot write the journal", error != 0 ? error : sync_error);
  }
  PublishFile(temporary, path);
}

// The whole, checked entries of the journal open as `fd`, from `offset` on; the first torn or
// damaged entry ends them. Sets `*end` to the offset after the last whole entry.
std::vector<JournalEntry> LoadEntries(int fd, const std::string& path, uint64_t offset,
                                      uint64_t* end) {
  std::vector<JournalEntry> entries;
  std::string payload;
  const uint64_t file_size = FileSize(fd);
  while (true) {
    uint32_t head[3];
    // An entry longer than the rest of the file is torn: it ends the entries unallocated.
    if (!ReadAt(fd, offset, head, kEntryHeadSize, path) || head[0] != kEntryMagic ||
        head[1] < kPayloadFixedSize || offset + kEntryHeadSize + head[1] > file_size) {
      break;
    }
    payload.resize(head[1]);
    if (!ReadAt(fd, offset + kEntryHeadSize, payload.data(), payload.size(), path) ||
        Crc32(payload.data(), payload.size()) != head[2]) {
      break;
    }
    const char* in = payload.data();
    JournalEntry entry;
    entry.row = Get<uint64_t>(in);
    entry.source_width = Get<int32_t>(in);
    entry.source_height = Get<int32_t>(in);
    entry.coverage = Get<float>(in);
    entry.hint_size.width = Get<int32_t>(in);
    entry.hint_size.height = Get<int32_t>(in);
    const uint32_t image_bytes = Get<uint32_t>(in);
    entry.disparity_bytes = Get<uint32_t>(in);
    entry.setting_bytes = Get<uint32_t>(in);
    const uint64_t known =
        uint64_t{kPayloadFixedSize} + image_bytes + entry.disparity_bytes + entry.setting_bytes;
    if (known > payload.size()) break;
    entry.confidence_bytes = static_cast<uint32_t>(payload.size() - known);
    entry.image.assign(in, image_bytes);
    entry.chunks_offset = offset + kEntryHeadSize + kPayloadFixedSize + image_bytes;
    entries.push_back(std::move(entry));
    offset += kEntryHeadSize + payload.size();
  }
  *end = offset;
  return entries;
}

}  // namespace

HintJournal::HintJournal(const std::string& path, const std::string& job) : path_(path) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    if (errno != ENOENT) FailSystem(path, "cannot open the journal", errno);
    CreateJournal(path, job);
  }
  fd_ = OpenJournal(path, O_RDWR);
  try {
    // The lock goes with the process, so a killed run never leaves it behind.
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (errno != EWOULDBLOCK) FailSystem(path, "cannot lock the journal", errno);
      throw StoreError(
          path,
          "another depth-hints run is writing this journal; wait for it to end or stop it "
          "(it resumes from what it journaled)");
    }
    const std::string stored_job = ReadHeader(fd_, path, &end_);
    if (stored_job != job) {
      throw StoreError(
          path,
          fmt::format(
              "this journal belongs to another job; delete it to start over, or resume with the "
              "options of that job:\n  journal: {}\n  now:     {}",
              stored_job, job));
    }
    loaded_ = LoadEntries(fd_, path, end_, &end_);
    if (ftruncate(fd_, static_cast<off_t>(end_)) != 0) {
      FailSystem(path, "cannot cut the torn end off the journal", errno);
    }
  } catch (...) {
    close(fd_);
    throw;
  }
  entries_ = loaded_;
}

HintJournal::~HintJournal() {
  if (fd_ >= 0) close(fd_);
}

std::vector<JournalEntry> HintJournal::ReadEntries(const std::string& path) {
  const int fd = OpenJournal(path, O_RDONLY);
  try {
    uint64_t end = 0;
    ReadHeader(fd, path, &end);
    std::vector<JournalEntry> entries = LoadEntries(fd, path, end, &end);
    close(fd);
    return entries;
  } catch (...) {
    close(fd);
    throw;
  }
}

void HintJournal::Append(size_t row, const std::string& image, const ImageRecord& record,
                         const EncodedHint& hint) {
  std::string payload;
  payload.reserve(kPayloadFixedSize + image.size() + hint.disparity_chunk.size() +
                  hint.setting_chunk.size());
  Put<uint64_t>(payload, row);
  Put<int32_t>(payload, record.source_width);
  Put<int32_t>(payload, record.source_height);
  Put<float>(payload, record.coverage);
  Put<int32_t>(payload, hint.size.width);
  Put<int32_t>(payload, hint.size.height);
  Put<uint32_t>(payload, static_cast<uint32_t>(image.size()));
  Put<uint32_t>(payload, static_cast<uint32_t>(hint.disparity_chunk.size()));
  Put<uint32_t>(payload, static_cast<uint32_t>(hint.setting_chunk.size()));
  payload += image;
  payload.append(hint.disparity_chunk.begin(), hint.disparity_chunk.end());
  payload.append(hint.setting_chunk.begin(), hint.setting_chunk.end());
  payload.append(hint.confidence_chunk.begin(), hint.confidence_chunk.end());

  std::string bytes;
  bytes.reserve(kEntryHeadSize + payload.size());
  Put<uint32_t>(bytes, kEntryMagic);
  Put<uint32_t>(bytes, static_cast<uint32_t>(payload.size()));
  Put<uint32_t>(bytes, Crc32(payload.data(), payload.size()));
  bytes += payload;
  const int error = WriteAt(fd_, end_, bytes);
  if (error != 0) {
    // A torn entry would be dropped on reopening anyway; cutting it keeps the file clean.
    [[maybe_unused]] const int ignored = ftruncate(fd_, static_cast<off_t>(end_));
    FailSystem(path_, fmt::format("cannot append image {} to the journal", image), error);
  }
  JournalEntry entry;
  entry.row = row;
  entry.image = image;
  entry.source_width = record.source_width;
  entry.source_height = record.source_height;
  entry.coverage = record.coverage;
  entry.hint_size = hint.size;
  entry.chunks_offset = end_ + kEntryHeadSize + kPayloadFixedSize + image.size();
  entry.disparity_bytes = static_cast<uint32_t>(hint.disparity_chunk.size());
  entry.setting_bytes = static_cast<uint32_t>(hint.setting_chunk.size());
  entry.confidence_bytes = static_cast<uint32_t>(hint.confidence_chunk.size());
  entries_.push_back(std::move(entry));
  end_ += bytes.size();
}

EncodedHint HintJournal::ReadHint(const JournalEntry& entry) const {
  EncodedHint hint;
  hint.size = entry.hint_size;
  hint.disparity_chunk.resize(entry.disparity_bytes);
  hint.setting_chunk.resize(entry.setting_bytes);
  hint.confidence_chunk.resize(entry.confidence_bytes);
  const uint64_t confidence_offset =
      entry.chunks_offset + entry.disparity_bytes + entry.setting_bytes;
  if (!ReadAt(fd_, entry.chunks_offset, hint.disparity_chunk.data(), entry.disparity_bytes,
              path_) ||
      !ReadAt(fd_, entry.chunks_offset + entry.disparity_bytes, hint.setting_chunk.data(),
              entry.setting_bytes, path_) ||
      !ReadAt(fd_, confidence_offset, hint.confidence_chunk.data(), entry.confidence_bytes,
              path_)) {
    throw StoreError(path_, fmt::format("the journal ends inside the entry of {}", entry.image));
  }
  return hint;
}

void HintJournal::Sync() {
  if (fdatasync(fd_) != 0) FailSystem(path_, "cannot sync the journal", errno);
}

}  // namespace depth_hints
