#pragma once
// ECMAScript regular expressions for the tests, compiled once in tests/regex_support.cpp.
// <regex> is the heaviest header a test could include: each file that instantiated
// std::regex, std::sregex_iterator and friends spent ~4 s (GCC -O3) to ~9 s (clang with
// ASan) on that alone, in each of the three CI builds. Test files use these functions and
// never include <regex>.
#include <optional>
#include <string>
#include <vector>

namespace servolife::test {

// A match's text followed by its capture groups: m[0] is the whole match, m[i] group i.
using RegexGroups = std::vector<std::string>;

// Whether `pattern` matches the whole of `text`.
bool regex_full_match(const std::string& text, const std::string& pattern);
// The whole match and groups when `pattern` matches the whole of `text`.
std::optional<RegexGroups> regex_match_groups(const std::string& text, const std::string& pattern);
// Whether `pattern` matches somewhere in `text`.
bool regex_contains(const std::string& text, const std::string& pattern);
// Every non-overlapping match of `pattern` in `text`, left to right.
std::vector<RegexGroups> regex_find_all(const std::string& text, const std::string& pattern);
// `text` with every match of `pattern` replaced by `replacement` ($1 etc. refer to groups).
std::string regex_replace_all(const std::string& text, const std::string& pattern,
                              const std::string& replacement);

}  // namespace servolife::test
