// docs/running.md states the checkpoint format version: it must be the code's kCheckpointVersion
// (engine/mc/checkpoint.hpp). Read from "Interrupting and resuming", the Format bullet.
#include <string>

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
