#include "store/hint_journal.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>

#include "dataset/input_text.h"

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

// The entry at `offset` if it is whole and its CRC matches, and its size in the file.
std::optional<JournalEntry> EntryAt(int fd, const std::string& path, uint64_t offset,
                                    uint64_t file_size, std::string* payload, uint64_t* size) {
  uint32_t head[3];
  // An entry longer than the rest of the file is torn or damaged: it is not allocated.
  if (!ReadAt(fd, offset, head, kEntryHeadSize, path) || head[0] != kEntryMagic ||
      head[1] < kPayloadFixedSize || offset + kEntryHeadSize + head[1] > file_size) {
    return std::nullopt;
  }
  payload->resize(head[1]);
  if (!ReadAt(fd, offset + kEntryHeadSize, payload->data(), payload->size(), path) ||
      Crc32(payload->data(), payload->size()) != head[2]) {
    return std::nullopt;
  }
  const char* in = payload->data();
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
  if (known > payload->size()) return std::nullopt;
  entry.confidence_bytes = static_cast<uint32_t>(payload->size() - known);
  entry.image.assign(in, image_bytes);
  entry.chunks_offset = offset + kEntryHeadSize + kPayloadFixedSize + image_bytes;
  *size = kEntryHeadSize + payload->size();
  return entry;
}

// The first offset after `from` at which an entry's magic number is, or `file_size`.
uint64_t NextEntryMagic(int fd, const std::string& path, uint64_t from, uint64_t file_size) {
  constexpr size_t kBlock = size_t{1} << 20;
  std::string block;
  const std::string magic(reinterpret_cast<const char*>(&kEntryMagic), sizeof(kEntryMagic));
  for (uint64_t start = from + 1; start + magic.size() <= file_size;
       start += kBlock - (magic.size() - 1)) {
    block.resize(static_cast<size_t>(std::min<uint64_t>(kBlock, file_size - start)));
    if (!ReadAt(fd, start, block.data(), block.size(), path)) break;
    const size_t found = block.find(magic);
    if (found != std::string::npos) return start + found;
  }
  return file_size;
}

// The whole, checked entries of the journal open as `fd`, from `offset` on. Bytes that are no
// whole entry (a damaged one) are skipped up to the next whole entry and counted in `*dropped`;
// at the end of the file they are a torn tail. Sets `*end` to the offset after the last whole
// entry.
std::vector<JournalEntry> LoadEntries(int fd, const std::string& path, uint64_t offset,
                                      uint64_t* end, size_t* dropped) {
  std::vector<JournalEntry> entries;
  std::string payload;
  const uint64_t file_size = FileSize(fd);
  bool skipping = false;
  *end = offset;
  *dropped = 0;
  while (offset < file_size) {
    uint64_t size = 0;
    std::optional<JournalEntry> entry = EntryAt(fd, path, offset, file_size, &payload, &size);
    if (!entry) {
      skipping = true;
      offset = NextEntryMagic(fd, path, offset, file_size);
      continue;
    }
    if (skipping) ++*dropped;
    skipping = false;
    entries.push_back(std::move(*entry));
    offset += size;
    *end = offset;
  }
  return entries;
}

// Whether the `size` bytes of the file are the start of `header`: the journal's creation was cut
// short before its header was whole.
bool IsStartOf(int fd, const std::string& path, uint64_t size, const std::string& header) {
  if (size >= header.size()) return false;
  std::string start(static_cast<size_t>(size), '\0');
  return ReadAt(fd, 0, start.data(), start.size(), path) &&
         header.compare(0, start.size(), start) == 0;
}

// Opens the journal at `path`, creating it with O_EXCL when there is none, and locks it. Returns
// a descriptor of the file that is at `path` while it is locked (one removed or replaced by the
// run that held it before is let go and opened again).
int OpenLocked(const std::string& path) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    int fd = open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno == EEXIST) fd = open(path.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0 && errno == ENOENT) continue;  // removed in between: created on the next try
    if (fd < 0) FailSystem(path, "cannot open the journal", errno);
    // The lock goes with the process, so a killed run never leaves it behind.
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      close(fd);
      if (error != EWOULDBLOCK) FailSystem(path, "cannot lock the journal", error);
      throw StoreError(
          path,
          "another depth-hints run is making this store and writing this journal; wait for it "
          "to end or stop it (it resumes from what it journaled)");
    }
    struct stat opened {
    }, named{};
    if (fstat(fd, &opened) == 0 && stat(path.c_str(), &named) == 0 &&
        opened.st_dev == named.st_dev && opened.st_ino == named.st_ino) {
      return fd;
    }
    close(fd);
  }
  throw StoreError(path, "cannot open the journal: it is removed and made again as it is opened");
}

}  // namespace

HintJournal::HintJournal(const std::string& path, const std::string& job, bool start_over)
    : path_(path), fd_(OpenLocked(path)) {
  try {
    const std::string header = FileHeader(job);
    const uint64_t size = FileSize(fd_);
    created_ = start_over || size == 0 || IsStartOf(fd_, path, size, header);
    if (created_) {
      const int error = ftruncate(fd_, 0) != 0 ? errno : WriteAt(fd_, 0, header);
      if (error != 0 || fdatasync(fd_) != 0) {
        FailSystem(path, "cannot write the journal", error != 0 ? error : errno);
      }
      end_ = header.size();
    } else {
      const std::string stored_job = ReadHeader(fd_, path, &end_);
      if (stored_job != job) {
        throw StoreError(
            path,
            fmt::format("this journal belongs to another job; delete it to start over, or resume "
                        "with the options of that job:\n  journal: {}\n  now:     {}",
                        ShortText(stored_job, 4000), ShortText(job, 4000)));
      }
      loaded_ = LoadEntries(fd_, path, end_, &end_, &dropped_);
      if (ftruncate(fd_, static_cast<off_t>(end_)) != 0) {
        FailSystem(path, "cannot cut the torn end off the journal", errno);
      }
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

void HintJournal::Remove() {
  if (unlink(path_.c_str()) != 0 && errno != ENOENT) {
    FailSystem(path_, "cannot remove the journal", errno);
  }
}

std::vector<JournalEntry> HintJournal::ReadEntries(const std::string& path) {
  const int fd = OpenJournal(path, O_RDONLY);
  try {
    std::vector<JournalEntry> entries;
    uint64_t end = 0;
    if (FileSize(fd) == 0) {  // just created: its header is being written
      close(fd);
      return entries;
    }
    ReadHeader(fd, path, &end);
    size_t dropped = 0;
    entries = LoadEntries(fd, path, end, &end, &dropped);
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
