#pragma once
// Limits on config text, checked before the TOML parser sees it (toml++ recurses per nesting
// level and would overflow the stack on 50k nested dotted keys), and the bounded quoting of
// user text in error messages.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace servolife {

// A config is a few kB; 1 MiB leaves room for long uncertainty lists.
inline constexpr std::size_t kMaxConfigBytes = std::size_t{1} << 20;
// Tables, dotted-key components, arrays and inline tables nested in each other. The shipped
// configs need at most 4 (uncertainty.parameter[] with an inline dist table).
inline constexpr int kMaxConfigDepth = 32;
// Characters of a user's value or key quoted in an error message before it is cut.
inline constexpr std::size_t kMaxQuotedChars = 80;

// The bytes of a config file: refused (InputError, exit 2) unless it is a regular file of at
// most kMaxConfigBytes. Never blocks on a FIFO, never reads a device.
std::string read_config_file(const std::filesystem::path& path);

// Refuses text over kMaxConfigBytes or nested deeper than kMaxConfigDepth, naming `name`
// (and the line of the first too-deep level).
void check_config_text(std::string_view text, const std::string& name);

// `text` for an error message: at most kMaxQuotedChars characters (cut at a UTF-8 boundary,
// then "... (N bytes)"), control characters and invalid UTF-8 bytes escaped (\n, \xNN) so the
// message stays one line. quoted_text adds double quotes around the shown part.
std::string bounded_text(std::string_view text, std::size_t max_chars = kMaxQuotedChars);
std::string quoted_text(std::string_view text);

}  // namespace servolife
