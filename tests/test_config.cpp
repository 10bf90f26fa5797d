// Config loading: the baseline parses; bad input is rejected with file, line and key.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "engine/config/config.hpp"
#include "engine/toml/reader.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/sha256.hpp"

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

// A renamed key (engine/config/renamed_keys.hpp) is an error naming the new key, its line and
// why: as a config key (the new one is then missing) and as an uncertain input's path.
TEST_CASE("a renamed config key is an error naming the new key", "[config]") {
  const std::string old_key = error_of(
      replace(baseline_text(), "characteristic_diameter_um = 44.0", "mean_diameter_um = 44.0"));
  CHECK_THAT(old_key, Catch::Contains("bad.toml:"));
  CHECK_THAT(old_key, Catch::Contains("erosion.particles.characteristic_diameter_um"));
  CHECK_THAT(old_key, Catch::Contains("found 'mean_diameter_um' at bad.toml:"));
  CHECK_THAT(old_key, Catch::Contains("it was renamed 'characteristic_diameter_um'"));
  CHECK_THAT(old_key, Catch::Contains("not a mean"));
  // Both keys: the new one is read, the old one is an unknown key that says it was renamed.
  const std::string both =
      error_of(replace(baseline_text(), "characteristic_diameter_um = 44.0",
                       "characteristic_diameter_um = 44.0\nmean_diameter_um = 44.0"));
  CHECK_THAT(both, Catch::Contains("unknown key 'erosion.particles.mean_diameter_um': it was "
                                   "renamed 'erosion.particles.characteristic_diameter_um'"));
  const std::string uncertain =
      error_of(baseline_text() +
               "\n[[uncertainty.parameter]]\npath = \"erosion.particles.mean_diameter_um\"\n"
               "dist = \"uniform\"\nlower = 40.0\nupper = 50.0\n");
  CHECK_THAT(uncertain, Catch::Contains("\"erosion.particles.mean_diameter_um\" was renamed "
                                        "\"erosion.particles.characteristic_diameter_um\""));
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

// ---- the reading mechanism's limits (issue 25, "Configs and values") ----------------------

TEST_CASE("an integer key is range-checked in its target type before any conversion", "[config]") {
  // 4294967297 = 2^32 + 1 passed Range::at_least(0) and a static_cast<int> made it 1.
  const std::string text = replace(baseline_text(), "max_class = 8 ",
                                   "max_class = 8\nreset_every_intervals = 4294967297 ");
  const std::string msg = error_of(text);
  CHECK_THAT(msg, Catch::Contains("bad.toml:119"));
  CHECK_THAT(msg, Catch::Contains("life.trajectory.reset_every_intervals"));
  CHECK_THAT(msg, Catch::Contains("value 4294967297 intervals is out of range"));
  CHECK_THAT(msg, Catch::Contains("allowed: [0, 2147483647]"));  // INT_MAX, the field's type
  // The largest int still loads, and keeps its value.
  const Config c = load_config_string(replace(baseline_text(), "max_class = 8 ",
                                              "max_class = 8\nreset_every_intervals = 2147483647 "),
                                      "ok.toml");
  CHECK(c.life.trajectory.reset_every == 2147483647);
  // Unsigned targets refuse negatives in their own type too.
  CHECK_THAT(error_of(replace(baseline_text(), "[demand]", "[monte_carlo]\nseed = -1\n\n[demand]")),
             Catch::Contains("monte_carlo.seed") && Catch::Contains("value -1"));
}

TEST_CASE("a quoted key holding a dot is refused, not read as a path", "[config]") {
  // "jet_amplifier.kp" in [valve] is one key named jet_amplifier.kp; its dotted path equals
  // the real valve.jet_amplifier.kp's, so it passed the unknown-key check and was ignored.
  const std::string text = replace(baseline_text(), "[valve.torque_motor]",
                                   "[valve]\n\"jet_amplifier.kp\" = 1.0\n\n[valve.torque_motor]");
  const std::string msg = error_of(text);
  CHECK_THAT(msg, Catch::Contains("bad.toml:8:"));
  CHECK_THAT(msg, Catch::Contains("key \"jet_amplifier.kp\" in [valve]"));
  CHECK_THAT(msg, Catch::Contains("only ASCII letters, digits, '_' and '-'"));
  // An index-like quoted key and an empty one alike.
  CHECK_THAT(error_of(replace(baseline_text(), "Ja = 4.0e-7", "\"Ja[0]\" = 4.0e-7")),
             Catch::Contains("key \"Ja[0]\" in [valve.torque_motor]"));
  CHECK_THAT(error_of(replace(baseline_text(), "Ja = 4.0e-7", "\"\" = 1\nJa = 4.0e-7")),
             Catch::Contains("key \"\" in [valve.torque_motor]"));
  // A quoted key that is a bare name is the same key (TOML) and loads.
  CHECK(error_of(replace(baseline_text(), "Ja = 4.0e-7", "\"Ja\" = 4.0e-7")).empty());
}

TEST_CASE("nesting depth and size are bounded before the TOML parser runs", "[config]") {
  std::string dotted = "a";
  for (int i = 0; i < 50000; ++i) dotted += ".a";
  const std::string dotted_msg = error_of(dotted + " = 1\n");  // toml++ overflowed its stack
  CHECK_THAT(dotted_msg, Catch::Contains("bad.toml:1: "));
  CHECK_THAT(dotted_msg, Catch::Contains("nested 33 deep here; at most 32 levels allowed"));
  std::string header = "[a";
  for (int i = 0; i < 100000; ++i) header += ".a";
  CHECK_THAT(error_of("# c\n" + header + "]\n"),
             Catch::Contains("bad.toml:2: ") && Catch::Contains("at most 32 levels"));
  CHECK_THAT(error_of("x = " + std::string(100000, '[') + "\n"),
             Catch::Contains("bad.toml:1: ") && Catch::Contains("at most 32 levels"));
  std::string inline_tables = "x = ";
  for (int i = 0; i < 40; ++i) inline_tables += "{ a = ";
  CHECK_THAT(error_of(inline_tables + "1" + std::string(40, '}') + "\n"),
             Catch::Contains("at most 32 levels"));
  // 32 levels is allowed (and then read as unknown keys), brackets in strings and comments
  // do not count, and a multi-line array counts its lines.
  std::string ok = "a";
  for (int i = 1; i < 32; ++i) ok += ".a";
  CHECK_THAT(error_of(ok + " = 1\n" + baseline_text()), Catch::Contains("unknown key 'a'"));
  CHECK_THAT(error_of("s = \"" + std::string(100, '[') + "\" # [[[[\n" + baseline_text()),
             Catch::Contains("unknown key 's'"));
  CHECK_THAT(
      error_of(
          "x = "
          "[\n1,\n[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n"),
      Catch::Contains("bad.toml:3: "));
  // Size: one byte over 1 MiB is refused by its size, whatever it holds.
  const std::string big = baseline_text() + "#" + std::string(std::size_t{1} << 20, 'x') + "\n";
  CHECK_THAT(error_of(big), Catch::Contains("bad.toml: the config is") &&
                                Catch::Contains("at most 1048576 bytes (1 MiB) allowed"));
}

TEST_CASE("a config file must be a regular file", "[config]") {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("servolife_cfgdir_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto load_error = [](const fs::path& p) {
    try {
      load_config(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // A directory was "missing required key 'valve'".
  CHECK_THAT(load_error(dir), Catch::Contains(dir.string() + ": is a directory; a config must "
                                                             "be a regular file of at most"));
  // A FIFO blocked forever (no writer): refused at once.
  const fs::path fifo = dir / "fifo.toml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(load_error(fifo), Catch::Contains("fifo.toml: is a FIFO"));
  // /dev/zero grew to gigabytes.
  CHECK_THAT(load_error("/dev/zero"), Catch::Contains("/dev/zero: is a character device"));
  CHECK_THAT(load_error(dir / "absent.toml"),
             Catch::Contains("absent.toml: cannot open config file: No such file"));
  // Over 1 MiB on disk: refused from its size.
  {
    std::ofstream big(dir / "big.toml", std::ios::binary);
    big << std::string((std::size_t{1} << 20) + 1, '#');
  }
  CHECK_THAT(load_error(dir / "big.toml"),
             Catch::Contains("big.toml: the config is 1048577 bytes; at most 1048576"));
  fs::remove_all(dir);
}

TEST_CASE("a quoted value in an error is cut to a bounded prefix", "[config]") {
  const std::string huge(900000, 'A');  // within the 1 MiB file limit
  const std::string msg =
      error_of(replace(baseline_text(), "standard = \"GJB420B\"", "standard = \"" + huge + "\""));
  CHECK_THAT(msg, Catch::Contains("contamination.standard"));
  CHECK_THAT(msg, Catch::Contains("\"" + std::string(80, 'A') + "... (900000 bytes)\""));
  CHECK(msg.size() < 400);
  // Wrong-type and unknown-key messages quote through the same helper, control bytes escaped.
  CHECK_THAT(error_of(replace(baseline_text(), "Ja = 4.0e-7", "Ja = \"a\\nb\\u0007\"")),
             Catch::Contains("a string \"a\\nb\\x07\""));
  const std::string long_key(5000, 'k');
  const std::string key_msg =
      error_of(replace(baseline_text(), "Ja = 4.0e-7", "Ja = 4.0e-7\n" + long_key + " = 1"));
  CHECK_THAT(key_msg, Catch::Contains("unknown key 'valve.torque_motor.kkkk"));
  CHECK(key_msg.size() < 400);
}

TEST_CASE("a missing required key names the unknown key that looks like it", "[config]") {
  // Short keys too: Khx is one insertion away from Kh. (kc, the first example, is derived
  // when left out since issue 19.8, so kcx is now an unknown key with "did you mean 'kc'".)
  const std::string msg = error_of(replace(baseline_text(), "Kh = 2.0e5", "Khx = 2.0e5"));
  CHECK_THAT(msg, Catch::Contains("bad.toml:18: missing required key 'valve.spool.Kh'"));
  CHECK_THAT(msg, Catch::Contains("found unknown key 'Khx' at bad.toml:23: did you mean 'Kh'?"));
  CHECK_THAT(error_of(replace(baseline_text(), "kc = 1.1e-13", "kcx = 1.1e-13")),
             Catch::Contains("bad.toml:46:") && Catch::Contains("unknown key 'valve.linear.kcx'") &&
                 Catch::Contains("did you mean 'kc'?"));
  // Case only.
  CHECK_THAT(error_of(replace(baseline_text(), "Ja = 4.0e-7", "JA = 4.0e-7")),
             Catch::Contains("found unknown key 'JA' at bad.toml:") &&
                 Catch::Contains("did you mean 'Ja'?"));
  // A one-letter substitution of a short key is not guessed: Km for Kt would name a real key.
  CHECK_THAT(error_of(replace(baseline_text(), "Kt = ", "Kx = ")),
             !Catch::Contains("found unknown key"));
  // A rule failing on a defaulted key names the misspelling beside it.
  const std::string uq = [] {
    std::ifstream in(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/uq-baseline.toml");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  std::string stop = replace(uq, "target_rel_se_mean = 0.0 ", "target_rel_se_mean = 0.01 ");
  stop = replace(stop, "max_samples = 0 ", "max_sampels = 100000 ");
  const std::string stop_msg = error_of(stop);
  CHECK_THAT(stop_msg,
             Catch::Contains("monte_carlo.stopping.max_samples': with a stopping target"));
  CHECK_THAT(stop_msg, Catch::Contains("found unknown key 'max_sampels' at bad.toml:242: did you "
                                       "mean 'max_samples'?"));
}
