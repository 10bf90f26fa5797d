// Checkpoints: exact serialization of the run state (accumulator in exact and sketch mode,
// trace, stopping schedule), corrupt files refused, and a run resumed from any checkpoint
// equal bit for bit to the uninterrupted run, at 1 and 2 threads and across thread counts.
// The expected values are the uninterrupted runs themselves (an independent execution path:
// no resume), compared with == on every double.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "engine/mc/checkpoint.hpp"
#include "engine/mc/random_streams.hpp"
#include "engine/run/run_setup.hpp"
#include "engine/util/version.hpp"
#include "lognormal_evaluator.hpp"

using namespace servolife;
using servolife::test::LognormalEvaluator;

namespace {

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string bytes_of(const Accumulator& a) {
  ByteWriter w;
  a.serialize(w);
  return w.take();
}

// Lives in (0, 2e4): failures with both modes and classes 6..8, censored above 15,000.
Accumulator filled(std::uint64_t cap, std::size_t n) {
  Accumulator acc({15000.0, cap, {}});
  for (std::size_t i = 0; i < n; ++i) {
    SampleRng rng = make_rng(7, i, Stream::parameters);
    const double u = uniform_open(rng);
    const double life = 2e4 * u;
    if (life >= 15000.0) {
      acc.add({15000.0, FailureMode::none, true, 0});
    } else {
      acc.add({life, u < 0.3 ? FailureMode::clamping : FailureMode::erosion, false,
               6 + static_cast<std::int32_t>(3 * u)});
    }
  }
  return acc;
}

RunSettings settings(StoppingRule rule, int threads) {
  RunSettings s;
  s.seed = 20240607;
  s.batch_size = 512;
  s.threads = threads;
  s.stopping = rule;
  s.horizon = 30000.0;
  return s;
}

const LognormalEvaluator kEval(30000.0);
const SamplingPlan kPlan(PlanKind::latin_hypercube, 2, 1024);

// Every checkpoint a run offers (checkpoint_every samples apart), through the file format.
std::vector<PipelineState> checkpoints_of(RunSettings s, std::uint64_t every) {
  std::vector<PipelineState> out;
  s.checkpoint_every = every;
  s.on_checkpoint = [&out](const PipelineState& state) {
    const std::string bytes = encode_checkpoint({}, state);
    out.push_back(decode_checkpoint(bytes).state);
  };
  run_samples(s, kEval, kPlan);
  return out;
}

void check_identical(const RunResult& a, const RunResult& b) {
  CHECK(a.accumulator == b.accumulator);  // every field, doubles compared with ==
  CHECK(bytes_of(a.accumulator) == bytes_of(b.accumulator));
  CHECK(a.trace == b.trace);
  CHECK(a.stop_reason == b.stop_reason);
  CHECK(a.batches == b.batches);
}

}  // namespace

TEST_CASE("accumulator and sketch serialization round-trips exactly", "[checkpoint]") {
  // Exact storage: 3,000 samples under a cap of 10^7.
  const Accumulator exact = filled(10'000'000, 3000);
  REQUIRE(exact.exact());
  // Past a cap of 100 failures: exact lives dropped, quantiles from the sketch.
  const Accumulator sketched = filled(100, 3000);
  REQUIRE_FALSE(sketched.exact());
  REQUIRE(sketched.failures() > 100);
  const Accumulator empty({15000.0, 5, {}});
  for (const Accumulator* a : {&exact, &sketched, &empty}) {
    const Accumulator& src = *a;
    const std::string bytes = bytes_of(src);
    ByteReader r(bytes);
    const Accumulator back = Accumulator::deserialize(r);
    r.expect_end();
    CHECK(back == src);
    CHECK(bytes_of(back) == bytes);
    CHECK(back.sketch().min() == src.sketch().min());
    CHECK(back.sketch().max() == src.sketch().max());
    CHECK(back.moments().mean == src.moments().mean);  // bitwise
    CHECK(back.moments().m2 == src.moments().m2);
    // The restored accumulator goes on as the original: one more sample, same state.
    Accumulator x = src, y = back;
    x.add({1234.5, FailureMode::erosion, false, 7});
    y.add({1234.5, FailureMode::erosion, false, 7});
    CHECK(bytes_of(x) == bytes_of(y));
  }
  // Truncated bytes never decode.
  const std::string bytes = bytes_of(sketched);
  for (std::size_t cut : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    ByteReader r(std::string_view(bytes).substr(0, cut));
    CHECK_THROWS_AS(Accumulator::deserialize(r), DecodeError);
  }
}

TEST_CASE("batch summaries round-trip exactly (the MPI message)", "[checkpoint]") {
  const Accumulator binner({30000.0, 100, {}});
  std::vector<SampleResult> results(512);
  BatchScratch scratch;
  const std::vector<double> u = [] {
    std::vector<double> v(1024);
    PlanCursor cursor(kPlan);
    cursor.fill(3, 0, v);
    return v;
  }();
  kEval.evaluate(3, 0, u, results, scratch);
  BatchSummary s;
  binner.summarize(results, s);
  ByteWriter w;
  s.serialize(w);
  BatchSummary back;
  ByteReader r(w.bytes());
  BatchSummary::deserialize_into(r, back);
  r.expect_end();
  Accumulator a({30000.0, 100, {}}), b({30000.0, 100, {}});
  a.merge_batch(s);
  b.merge_batch(back);
  CHECK(a == b);
  CHECK(back.lives == s.lives);
  CHECK(back.bins == s.bins);
}

TEST_CASE("checkpoint files: header round-trip, corrupt, truncated and other versions",
          "[checkpoint]") {
  const std::vector<PipelineState> states =
      checkpoints_of(settings(StoppingRule::fixed(6000), 2), 2000);
  REQUIRE(states.size() == 2);  // at 2,048 and 4,096 samples (rounded up to batches of 512)
  CHECK(states[0].accumulator.count() == 2048);
  CHECK(states[1].accumulator.count() == 4096);
  CheckpointHeader h;
  RunSettings identity_settings = settings(StoppingRule::fixed(6000), 2);
  identity_settings.config_sha256 = "abc";
  h.identity = run_identity("lhs", 6000, identity_settings);
  CHECK(h.identity.config_sha256 == "abc");
  h.config = "configs/x.toml";
  h.samples_csv_bytes = 12345;
  const std::string bytes = encode_checkpoint(h, states[1]);
  const Checkpoint back = decode_checkpoint(bytes);
  CHECK(back.header.identity == h.identity);
  CHECK(back.header.config == h.config);
  CHECK(back.header.samples_csv_bytes == 12345);
  CHECK(back.state == states[1]);

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x01;
  CHECK_THROWS_WITH(decode_checkpoint(flipped), Catch::Contains("checksum"));
  CHECK_THROWS_WITH(decode_checkpoint(bytes.substr(0, bytes.size() - 10)),
                    Catch::Contains("truncated"));
  std::string other_version = bytes;
  other_version[8] = 1;  // the u32 after the 8-byte magic: version 1, before sample_revision
  CHECK_THROWS_WITH(decode_checkpoint(other_version), Catch::Contains("checkpoint version 1"));
  CHECK_THROWS_WITH(decode_checkpoint("not a checkpoint at all"), Catch::Contains("magic"));

  RunIdentity other = h.identity;
  other.seed += 1;
  other.batch_size = 256;
  const auto diffs = identity_differences(h.identity, other);
  REQUIRE(diffs.size() == 2);
  CHECK(diffs[0] == "seed: checkpoint 20240607, this run 20240608");
  // A checkpoint of a build whose samples differ (another kSampleRevision) is another run.
  CHECK(h.identity.sample_revision == kSampleRevision);
  RunIdentity older = h.identity;
  older.sample_revision = kSampleRevision - 1;
  const auto revision = identity_differences(older, h.identity);
  REQUIRE(revision.size() == 1);
  CHECK_THAT(revision[0], Catch::StartsWith("sample revision") &&
                              Catch::EndsWith(fmt::format("checkpoint {}, this run {}",
                                                          kSampleRevision - 1, kSampleRevision)));
  CHECK(decode_checkpoint(encode_checkpoint(CheckpointHeader{older, h.config, 0, {}}, states[1]))
            .header.identity.sample_revision == kSampleRevision - 1);
}

TEST_CASE("a resumed run equals the uninterrupted run bit for bit", "[checkpoint][resume]") {
  struct Case {
    StoppingRule rule;
    std::uint64_t cap;
  };
  // Fixed N (20,003: a partial last batch), exact storage and past a cap of 2,000 failures
  // (the switch to the sketch happens before, at or after the resume point), and both
  // stopping targets (their check schedules must be restored; B10 to 0.015 stops after the
  // third checkpoint).
  const std::vector<Case> cases = {{StoppingRule::fixed(20003), 10'000'000},
                                   {StoppingRule::fixed(20003), 2000},
                                   {StoppingRule::mean_se(0.005, 200000), 10'000'000},
                                   {StoppingRule::b10_half_width(0.015, 200000), 10'000'000}};
  for (const Case& c : cases) {
    RunSettings base = settings(c.rule, 1);
    base.exact_storage_cap = c.cap;
    const RunResult full1 = run_samples(base, kEval, kPlan);
    RunSettings two = base;
    two.threads = 2;
    check_identical(full1, run_samples(two, kEval, kPlan));
    const std::vector<PipelineState> states = checkpoints_of(base, 1500);
    INFO("stopped at " << full1.accumulator.count());
    REQUIRE(states.size() >= 3);
    for (const std::size_t k : {std::size_t{0}, states.size() / 2, states.size() - 1}) {
      for (const int threads : {1, 2}) {  // same and different thread count as the first half
        RunSettings resumed = base;
        resumed.threads = threads;
        resumed.resume = &states[k];
        const RunResult r = run_samples(resumed, kEval, kPlan);
        check_identical(full1, r);
      }
    }
  }
}

TEST_CASE("a resume state that does not fit the run is refused", "[checkpoint][resume]") {
  const std::vector<PipelineState> states =
      checkpoints_of(settings(StoppingRule::fixed(6000), 1), 2000);
  RunSettings s = settings(StoppingRule::fixed(6000), 1);
  s.resume = &states[0];
  s.batch_size = 256;  // 4 batches of 256 are not the state's 2,048 samples
  CHECK_THROWS_AS(run_samples(s, kEval, kPlan), std::invalid_argument);
  s.batch_size = 512;
  s.horizon = 20000.0;  // other accumulator settings
  CHECK_THROWS_AS(run_samples(s, kEval, kPlan), std::invalid_argument);
}

TEST_CASE("run --resume refuses corrupt checkpoints and other runs (exit 2)", "[checkpoint][cli]") {
  namespace fs = std::filesystem;
  using servolife::test::run;
  const fs::path dir = servolife::test::temp_path("resume_cli");
  fs::remove_all(dir);
  // A completed run removes its checkpoint: resuming it is refused.
  const auto done = run("run " + servolife::test::kBaseline + " --samples 600 --out " +
                        dir.string() + " --checkpoint-every 256");
  REQUIRE(done.exit_code == 0);
  CHECK_FALSE(fs::exists(dir / "checkpoint.bin"));
  const auto missing = run("run --resume " + dir.string());
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Catch::Contains("checkpoint.bin: cannot open checkpoint"));

  // A checkpoint of this config at 256 samples, built as the run writes it.
  const Config c = load_config(servolife::test::kBaseline);
  PreparedRun prep = prepare_run(c, {600, std::nullopt, 1, std::nullopt});
  prep.settings.batch_size = 256;
  std::vector<PipelineState> states;
  RunSettings s = prep.settings;
  s.checkpoint_every = 256;
  s.on_checkpoint = [&states](const PipelineState& st) { states.push_back(st); };
  (void)run_samples(s, *prep.evaluator, *prep.plan);
  REQUIRE_FALSE(states.empty());
  const CheckpointHeader h{run_identity(prep.meta.plan, prep.meta.requested_samples, prep.settings),
                           servolife::test::kBaseline,
                           0,
                           {}};
  const std::string good = encode_checkpoint(h, states[0]);

  std::string corrupt = good;
  corrupt[40] ^= 0x10;
  write_bytes(dir / "checkpoint.bin", corrupt);
  const auto bad = run("run --resume " + dir.string());
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("checksum mismatch"));

  write_bytes(dir / "checkpoint.bin", good.substr(0, good.size() / 3));
  const auto cut = run("run --resume " + dir.string());
  CHECK(cut.exit_code == 2);
  CHECK_THAT(cut.err, Catch::Contains("truncated"));

  // The baseline's batch size differs from the checkpoint's 256: another run.
  write_bytes(dir / "checkpoint.bin", good);
  const auto other = run("run --resume " + dir.string() + " --seed 99");
  CHECK(other.exit_code == 2);
  CHECK_THAT(other.err, Catch::Contains("seed: checkpoint"));
  CHECK_THAT(other.err, Catch::Contains("batch size: checkpoint 256"));
  fs::remove_all(dir);
}

TEST_CASE("checkpoints are at least n/8 samples apart: their total cost is linear in N",
          "[checkpoint]") {
  // --checkpoint-every 1 once wrote the whole state after every batch: a cost quadratic in
  // N. Now each checkpoint follows the last after max(K, n / kCheckpointSpacing) samples.
  RunSettings s = settings(StoppingRule::fixed(300000), 1);
  s.checkpoint_every = 1;
  std::vector<std::uint64_t> at;
  s.on_checkpoint = [&at](const PipelineState& st) { at.push_back(st.accumulator.count()); };
  (void)run_samples(s, kEval, kPlan);
  REQUIRE(at.size() >= 2);
  std::uint64_t total = 0;
  for (std::size_t k = 0; k < at.size(); ++k) {
    total += at[k];
    if (k == 0) continue;
    const std::uint64_t gap = std::max<std::uint64_t>(1, at[k - 1] / kCheckpointSpacing);
    CHECK(at[k] - at[k - 1] >= gap);
    CHECK(at[k] - at[k - 1] < gap + 512);  // the next batch boundary (batches of 512)
  }
  // The state written in all, in samples: at most (spacing + 1) x N (a geometric series),
  // against N^2 / (2 x 512) = 8.8e7 when every batch was checkpointed.
  CHECK(total <= (kCheckpointSpacing + 1) * 300000);
  CHECK(at.size() < 60);
}

namespace {

namespace fs = std::filesystem;
const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";

// A run of uq-baseline killed (the test hook, just before summary.json's rename) after its
// periodic checkpoints: DIR holds checkpoint.bin (at 4,096 samples), samples.csv.tmp and a
// manifest saying "running", as after a SIGKILL.
void killed_run(const fs::path& dir, const std::string& args) {
  fs::remove_all(dir);
  const std::string cmd = "exec env SERVOLIFE_TEST_KILL_BEFORE_RENAME=summary.json " +
                          servolife::test::kBinary + " run " + kUq + " " + args +
                          " --samples-csv --checkpoint-every 2048 --out " + dir.string() +
                          " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(fs::exists(dir / "checkpoint.bin"));
  REQUIRE(fs::exists(dir / "samples.csv.tmp"));
}

void copy_over(const fs::path& from, const fs::path& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

}  // namespace

TEST_CASE("run --resume refuses a checkpoint or samples.csv of another run, naming it",
          "[checkpoint][cli][rundir]") {
  using servolife::test::read_file;
  using servolife::test::run;
  const fs::path a = servolife::test::temp_path("stranger_a");
  const fs::path seed = servolife::test::temp_path("stranger_seed");
  const fs::path n = servolife::test::temp_path("stranger_n");
  const fs::path saved = servolife::test::temp_path("stranger_saved");
  const fs::path ref = servolife::test::temp_path("stranger_ref");
  killed_run(a, "--samples 6000 --seed 8");
  killed_run(seed, "--samples 6000 --seed 7");  // same config, another seed
  killed_run(n, "--samples 7000 --seed 8");     // same config, another N
  fs::remove_all(saved);
  fs::copy(a, saved);

  // Another run's checkpoint copied in: the manifest records another run.
  copy_over(seed / "checkpoint.bin", a / "checkpoint.bin");
  const auto r1 = run("run --resume " + a.string());
  CHECK(r1.exit_code == 2);
  CHECK_THAT(r1.err, Catch::Contains("a checkpoint of another run") &&
                         Catch::Contains("seed: manifest.json 8, checkpoint.bin 7"));
  copy_over(n / "checkpoint.bin", a / "checkpoint.bin");
  const auto r2 = run("run --resume " + a.string());
  CHECK(r2.exit_code == 2);
  CHECK_THAT(r2.err, Catch::Contains("samples: manifest.json 6000, checkpoint.bin 7000"));
  // The checkpoint and the manifest both copied: the rows of samples.csv.tmp are not the
  // checkpoint's (once a 200,007-row splice of two runs).
  copy_over(seed / "checkpoint.bin", a / "checkpoint.bin");
  copy_over(seed / "manifest.json", a / "manifest.json");
  const auto r3 = run("run --resume " + a.string());
  CHECK(r3.exit_code == 2);
  CHECK_THAT(r3.err, Catch::Contains((a / "samples.csv.tmp").string() + ": its first") &&
                         Catch::Contains("rows of another run"));
  // Its own checkpoint and manifest, another run's rows.
  copy_over(saved / "checkpoint.bin", a / "checkpoint.bin");
  copy_over(saved / "manifest.json", a / "manifest.json");
  copy_over(seed / "samples.csv.tmp", a / "samples.csv.tmp");
  const auto r4 = run("run --resume " + a.string());
  CHECK(r4.exit_code == 2);
  CHECK_THAT(r4.err, Catch::Contains("rows of another run"));
  // samples.csv.tmp replaced by a symbolic link (to its own rows): never opened through it.
  fs::remove(a / "samples.csv.tmp");
  fs::create_symlink(saved / "samples.csv.tmp", a / "samples.csv.tmp");
  const std::string rows = read_file(saved / "samples.csv.tmp");
  const auto r5 = run("run --resume " + a.string());
  CHECK(r5.exit_code == 2);
  CHECK_THAT(r5.err, Catch::Contains("a symbolic link: not followed"));
  CHECK(read_file(saved / "samples.csv.tmp") == rows);
  fs::remove(a / "samples.csv.tmp");
  // Nothing was changed by the refusals: with its own files it resumes to the result of the
  // uninterrupted run (the reference).
  copy_over(saved / "samples.csv.tmp", a / "samples.csv.tmp");
  CHECK(read_file(a / "manifest.json") == read_file(saved / "manifest.json"));
  const auto ok = run("run --resume " + a.string());
  REQUIRE(ok.exit_code == 0);
  fs::remove_all(ref);
  REQUIRE(run("run " + kUq + " --samples 6000 --seed 8 --samples-csv --out " + ref.string())
              .exit_code == 0);
  CHECK(read_file(a / "samples.csv") == read_file(ref / "samples.csv"));
  auto summary = [&](const fs::path& d) {
    nlohmann::json j = nlohmann::json::parse(read_file(d / "summary.json"));
    j.erase("timing");
    return j;
  };
  CHECK(summary(a) == summary(ref));
  CHECK(nlohmann::json::parse(read_file(a / "manifest.json"))["state"] == "complete");
  for (const auto& d : {a, seed, n, saved, ref}) fs::remove_all(d);
}
