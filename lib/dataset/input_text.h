// Text taken from input files (split lists, manifests, stores): checking that an image's name
// can be a path inside a folder, and showing any text safely in messages and JSON.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace depth_hints {

// Longest image name (sequence or manifest id) accepted, in bytes.
inline constexpr size_t kMaxImageNameBytes = 1024;

// Why `name` (a sequence or manifest id, used as a relative folder path by export and as a key
// in the store) is not a safe image name, or empty when it is. Safe: 1..kMaxImageNameBytes
// bytes of valid UTF-8 without control characters (NUL included) or backslashes, not absolute,
// and made of non-empty '/'-separated parts none of which is "." or "..", so that it names
// exactly one folder inside whatever folder it is joined to.
std::string UnsafeNameReason(std::string_view name);

// `text` with every byte that is not part of valid UTF-8, and every control character, written
// as \xNN, so that the result is valid, printable UTF-8. The same text always gives the same
// result, and text that is already so is kept as it is (EscapeText(EscapeText(t)) ==
// EscapeText(t)): stores, messages and JSON show a name the same way.
std::string EscapeText(std::string_view text);

// EscapeText(text), cut to about `max_bytes` with "... (N bytes)" when longer: for messages.
std::string ShortText(std::string_view text, size_t max_bytes = 200);

}  // namespace depth_hints
