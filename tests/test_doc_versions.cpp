// docs/running.md states the checkpoint format version: it must be the code's kCheckpointVersion
// (engine/mc/checkpoint.hpp). Read from "Interrupting and resuming", the Format bullet.
#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "cli_support.hpp"
#include "engine/mc/checkpoint.hpp"
#include "regex_support.hpp"

TEST_CASE("docs/running.md's checkpoint format version is the code's", "[docs][checkpoint]") {
  const std::string doc = servolife::test::read_file(SERVOLIFE_SOURCE_DIR "/docs/running.md");
  const auto m = servolife::test::regex_find_all(doc, R"(`SVLCHKPT`, version \((\d+)\))");
  REQUIRE(m.size() == 1);
  CHECK(std::stoul(m[0][1]) == servolife::kCheckpointVersion);
  // One home: the README states no version of its own that could go stale.
  const std::string readme = servolife::test::read_file(SERVOLIFE_SOURCE_DIR "/README.md");
  CHECK(servolife::test::regex_find_all(readme, R"(SVLCHKPT)").empty());
}

// Every source path the documents cite exists, so a moved or renamed file cannot leave a
// document pointing at nothing (stems without .hpp/.cpp and folders count; globs are skipped).
TEST_CASE("every repository path the documents cite exists", "[docs]") {
  namespace fs = std::filesystem;
  const fs::path root = SERVOLIFE_SOURCE_DIR;
  std::vector<fs::path> documents = {root / "README.md", root / "DEVELOPERS.md"};
  for (const auto& e : fs::directory_iterator(root / "docs")) {
    if (e.path().extension() == ".md") documents.push_back(e.path());
  }
  REQUIRE(documents.size() >= 8);
  const std::string path_pattern =
      R"((?:^|[^A-Za-z0-9_./-])((?:engine|models|distributions|tests|bench|configs|scripts|docs|cmake|\.ci)/[A-Za-z0-9_./+-]*[A-Za-z0-9_/])([*<]?))";
  std::size_t cited = 0;
  for (const fs::path& doc : documents) {
    for (const auto& m :
         servolife::test::regex_find_all(servolife::test::read_file(doc.string()), path_pattern)) {
      if (!m[2].empty()) continue;  // a glob (tests/test_*.cpp) or a placeholder (corpus_<name>)
      const fs::path p = root / m[1];
      const bool exists =
          fs::exists(p) || fs::exists(p.string() + ".hpp") || fs::exists(p.string() + ".cpp");
      INFO(doc.filename().string() << " cites " << m[1]);
      CHECK(exists);
      ++cited;
    }
  }
  CHECK(cited > 100);  // the documents do cite their sources
}
