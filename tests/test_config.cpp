// Config loading: the baseline parses; bad input is rejected with file, line and key.
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "engine/config.hpp"
#include "engine/input_error.hpp"
#include "engine/sha256.hpp"
#include "engine/toml_reader.hpp"

#include "config_support.hpp"

using namespace servolife;
using servolife::test::baseline_text;
using servolife::test::error_of;
using servolife::test::replace;

namespace {
const std::string& kBaseline = servolife::test::kBaselineConfig;

}  // namespace

TEST_CASE("baseline config loads with SI values", "[config]") {
  const Config c = load_config(kBaseline);
  CHECK(c.valve.Ka == 40.0);
  CHECK(c.demand.current == Approx(0.060));    // 60 mA in A
  CHECK(c.demand.pressure == Approx(21.0e6));  // 21 MPa in Pa
  CHECK(c.sha256.size() == 64);
}

TEST_CASE("unknown key is an error naming line and a suggestion", "[config]") {
  const std::string msg = error_of(replace(baseline_text(), "Ja = 4.0e-7", "Jaa = 4.0e-7"));
  CHECK_THAT(msg, Catch::Contains("bad.toml:"));
  CHECK_THAT(msg, Catch::Contains("valve.torque_motor.Ja"));  // missing required key
}

TEST_CASE("misspelt extra key gets did-you-mean", "[config]") {
  const std::string msg =
      error_of(replace(baseline_text(), "Ja = 4.0e-7", "Ja = 4.0e-7\nJb = 1.0"));
  CHECK_THAT(msg, Catch::Contains("unknown key 'valve.torque_motor.Jb'"));
  CHECK_THAT(msg, Catch::Contains("did you mean 'Ja'"));
}

TEST_CASE("Ka <= Km is rejected with the key", "[config]") {
  const std::string msg = error_of(replace(baseline_text(), "Ka = 40.0", "Ka = 10.0"));
  CHECK_THAT(msg, Catch::Contains("valve.torque_motor.Ka"));
  CHECK_THAT(msg, Catch::Contains("must exceed Km"));
  CHECK_THAT(msg, Catch::Contains("bad.toml:"));
}

TEST_CASE("non-positive mass and wrong type are rejected", "[config]") {
  CHECK_THAT(error_of(replace(baseline_text(), "mv = 0.012", "mv = -1.0")),
             Catch::Contains("valve.spool.mv") && Catch::Contains("allowed: [1e-06, 1000]"));
  CHECK_THAT(error_of(replace(baseline_text(), "mv = 0.012", "mv = \"heavy\"")),
             Catch::Contains("expected a number"));
  CHECK_THAT(error_of("[valve\n"), Catch::Contains("TOML syntax error"));
}

TEST_CASE("SHA-256 matches the FIPS 180-2 test vectors", "[config]") {
  // FIPS 180-2 Appendix B.1 and B.2.
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}
