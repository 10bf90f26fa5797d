#include "regex_support.hpp"

#include <regex>

namespace servolife::test {

namespace {

RegexGroups groups_of(const std::smatch& m) {
  RegexGroups out;
  out.reserve(m.size());
  for (const auto& sub : m) out.push_back(sub.str());
  return out;
}

}  // namespace

bool regex_full_match(const std::string& text, const std::string& pattern) {
  return std::regex_match(text, std::regex(pattern));
}

std::optional<RegexGroups> regex_match_groups(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(pattern))) return std::nullopt;
  return groups_of(m);
}

bool regex_contains(const std::string& text, const std::string& pattern) {
  return std::regex_search(text, std::regex(pattern));
}

std::vector<RegexGroups> regex_find_all(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  std::vector<RegexGroups> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it) {
    out.push_back(groups_of(*it));
  }
  return out;
}

std::string regex_replace_all(const std::string& text, const std::string& pattern,
                              const std::string& replacement) {
  return std::regex_replace(text, std::regex(pattern), replacement);
}

}  // namespace servolife::test
