// Split lists: one image per line, "<sequence> <frame> <l|r>" (frame zero-padded or not),
// as the reference's splits/*.txt files.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dataset/image_id.h"
#include "util/output_file.h"

namespace depth_hints {

struct SplitLine {
  int line_number = 0;        // 1-based line in the file
  std::string text;           // the line without its line ending, as EscapeText shows it
  std::optional<ImageId> id;  // empty when the line is malformed or a duplicate
  std::string error;          // why `id` is empty
};

struct SplitList {
  std::string path;
  std::string sha256;            // hex SHA-256 of the file's bytes
  std::vector<SplitLine> lines;  // every non-blank line, in file order
};

// Parses one line; on failure returns a SplitLine without id and with the reason (a sequence
// that UnsafeNameReason refuses is malformed).
SplitLine ParseSplitLine(std::string_view text, int line_number);

// Reads a split list (a UTF-8 byte order mark is ignored). Malformed lines and repeats of an image
// are kept with their error, so that they are reported; blank lines are skipped. Throws
// std::runtime_error naming the file when it cannot be read.
SplitList ReadSplitList(const std::string& path);

// Writes one "<sequence> <frame> <l|r>" line per image under the output rule (a plain text list
// records no job: an existing file is replaced only with rule.overwrite or rule.made_for_job).
// Throws OutputError naming the file on failure.
void WriteSplitList(const std::string& path, const std::vector<ImageId>& images,
                    const OutputRule& rule = {});

// Hex SHA-256 of a byte string.
std::string Sha256Hex(std::string_view bytes);

}  // namespace depth_hints
