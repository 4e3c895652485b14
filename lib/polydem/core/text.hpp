// Checks of user text (names, file contents): valid UTF-8, no control
// characters. Used wherever a string from a user is stored, written into a
// file of another format, or printed.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace polydem {

/// Why `text` is not clean UTF-8 ("byte 0x0A at offset 3 is a control
/// character", ...), or "" when it is. `line_breaks` allows tab, LF and CR
/// (file contents); otherwise every control character is refused (names).
/// `offset` (may be null) receives the offending byte's offset.
std::string text_problem(std::string_view text, bool line_breaks, std::size_t* offset = nullptr);

/// `text` with each control character replaced by '?': for messages.
std::string printable(std::string_view text);

}  // namespace polydem
