#include "engine/mc/checkpoint.hpp"

#include <fmt/format.h>

#include "engine/util/input_error.hpp"
#include "engine/util/output.hpp"
#include "engine/util/sha256.hpp"
#include "engine/util/version.hpp"

namespace servolife {

namespace {

constexpr std::string_view kMagic = "SVLCHKPT";
constexpr std::size_t kDigestChars = 64;

void write_optional(ByteWriter& w, const std::optional<double>& v) {
  w.put_bool(v.has_value());
  w.put(v.value_or(0.0));
}

std::optional<double> read_optional(ByteReader& r) {
  const bool has = r.get_bool();
  const auto v = r.get<double>();
  return has ? std::optional<double>(v) : std::nullopt;
}

void write_quantile(ByteWriter& w, const LifeQuantile& q) {
  w.put(q.p);
  write_optional(w, q.value);
  write_optional(w, q.lower);
  write_optional(w, q.upper);
  w.put_bool(q.censored);
  w.put_bool(q.upper_censored);
  w.put(q.ranks.point);
  w.put(q.ranks.lower);
  w.put(q.ranks.upper);
  w.put(q.ranks.coverage);
  w.put_bool(q.from_sketch);
}

LifeQuantile read_quantile(ByteReader& r) {
  LifeQuantile q;
  q.p = r.get<double>();
  q.value = read_optional(r);
  q.lower = read_optional(r);
  q.upper = read_optional(r);
  q.censored = r.get_bool();
  q.upper_censored = r.get_bool();
  q.ranks.point = r.get<std::uint64_t>();
  q.ranks.lower = r.get<std::uint64_t>();
  q.ranks.upper = r.get<std::uint64_t>();
  q.ranks.coverage = r.get<double>();
  q.from_sketch = r.get_bool();
  return q;
}

void write_rule(ByteWriter& w, const StoppingRule& s) {
  w.put(static_cast<std::uint8_t>(s.criterion));
  w.put(s.samples);
  w.put(s.min_samples);
  w.put(s.target);
  w.put(s.confidence);
  w.put(s.check_growth);
}

StoppingRule read_rule(ByteReader& r) {
  StoppingRule s;
  const auto c = r.get<std::uint8_t>();
  if (c > 2) throw DecodeError("stopping criterion out of range");
  s.criterion = static_cast<StopCriterion>(c);
  s.samples = r.get<std::uint64_t>();
  s.min_samples = r.get<std::uint64_t>();
  s.target = r.get<double>();
  s.confidence = r.get<double>();
  s.check_growth = r.get<double>();
  return s;
}

std::string describe_rule(const StoppingRule& s) {
  return fmt::format("{} (samples {}, min {}, target {}, confidence {})", to_string(s.criterion),
                     s.samples, s.min_samples, s.target, s.confidence);
}

}  // namespace

void write_identity(ByteWriter& w, const RunIdentity& id) {
  w.put_string(id.config_sha256);
  w.put(id.seed);
  w.put_string(id.plan);
  w.put(id.requested_samples);
  write_rule(w, id.stopping);
  w.put(id.batch_size);
  w.put(id.horizon);
  w.put(id.exact_storage_cap);
  w.put(id.sketch.lower);
  w.put(id.sketch.upper);
  w.put(id.sketch.relative_width);
  w.put(id.trace_confidence);
  w.put(id.trace_growth);
  w.put(id.sample_revision);
}

RunIdentity read_identity(ByteReader& r) {
  RunIdentity id;
  id.config_sha256 = r.get_string();
  id.seed = r.get<std::uint64_t>();
  id.plan = r.get_string();
  id.requested_samples = r.get<std::uint64_t>();
  id.stopping = read_rule(r);
  id.batch_size = r.get<std::uint64_t>();
  id.horizon = r.get<double>();
  id.exact_storage_cap = r.get<std::uint64_t>();
  id.sketch.lower = r.get<double>();
  id.sketch.upper = r.get<double>();
  id.sketch.relative_width = r.get<double>();
  id.trace_confidence = r.get<double>();
  id.trace_growth = r.get<double>();
  id.sample_revision = r.get<std::uint32_t>();
  return id;
}

RunIdentity run_identity(std::string_view plan, std::uint64_t requested_samples,
                         const RunSettings& s) {
  RunIdentity id;
  id.config_sha256 = s.config_sha256;
  id.seed = s.seed;
  id.plan = std::string(plan);
  id.requested_samples = requested_samples;
  id.stopping = s.stopping;
  id.batch_size = s.batch_size;
  id.horizon = s.horizon;
  id.exact_storage_cap = s.exact_storage_cap;
  id.sketch = s.sketch;
  id.trace_confidence = s.trace_confidence;
  id.trace_growth = s.trace_growth;
  id.sample_revision = kSampleRevision;
  return id;
}

std::vector<std::string> identity_differences(const RunIdentity& a, const RunIdentity& b,
                                              std::string_view a_name, std::string_view b_name) {
  std::vector<std::string> out;
  auto diff = [&](std::string_view what, const auto& x, const auto& y) {
    if (!(x == y)) out.push_back(fmt::format("{}: {} {}, {} {}", what, a_name, x, b_name, y));
  };
  diff("config SHA-256", a.config_sha256, b.config_sha256);
  diff("seed", a.seed, b.seed);
  diff("plan", a.plan, b.plan);
  diff("samples", a.requested_samples, b.requested_samples);
  diff("stopping rule", describe_rule(a.stopping), describe_rule(b.stopping));
  if (!(a.stopping == b.stopping) && describe_rule(a.stopping) == describe_rule(b.stopping)) {
    out.emplace_back("stopping rule: check schedule differs");
  }
  diff("batch size", a.batch_size, b.batch_size);
  diff("horizon (flights)", a.horizon, b.horizon);
  diff("exact storage cap", a.exact_storage_cap, b.exact_storage_cap);
  if (!(a.sketch == b.sketch)) out.emplace_back("quantile sketch settings differ");
  diff("trace confidence", a.trace_confidence, b.trace_confidence);
  diff("trace growth", a.trace_growth, b.trace_growth);
  diff("sample revision (the per-sample model and streams of the build that wrote it)",
       a.sample_revision, b.sample_revision);
  return out;
}

void write_trace_point(ByteWriter& w, const TracePoint& t) {
  w.put(t.samples);
  w.put(t.mean);
  w.put(t.se);
  w.put(t.mean_lower);
  w.put(t.mean_upper);
  write_quantile(w, t.b10);
}

TracePoint read_trace_point(ByteReader& r) {
  TracePoint t;
  t.samples = r.get<std::uint64_t>();
  t.mean = r.get<double>();
  t.se = r.get<double>();
  t.mean_lower = r.get<double>();
  t.mean_upper = r.get<double>();
  t.b10 = read_quantile(r);
  return t;
}

// What a pipeline state and a run result share: the batches, the accumulator and the trace.
template <class Accumulated>
void write_accumulated(ByteWriter& w, const Accumulated& a) {
  w.put(a.batches);
  a.accumulator.serialize(w);
  w.put<std::uint64_t>(a.trace.size());
  for (const TracePoint& t : a.trace) write_trace_point(w, t);
}

template <class Accumulated>
void read_accumulated(ByteReader& r, Accumulated& a) {
  a.batches = r.get<std::uint64_t>();
  a.accumulator = Accumulator::deserialize(r);
  const std::uint64_t n = r.get_size(5 * sizeof(double));
  a.trace.reserve(n);
  for (std::uint64_t k = 0; k < n; ++k) a.trace.push_back(read_trace_point(r));
}

void write_state(ByteWriter& w, const PipelineState& state) {
  write_accumulated(w, state);
  w.put(state.next_trace);
  w.put(state.next_check);
}

PipelineState read_state(ByteReader& r) {
  PipelineState state;
  read_accumulated(r, state);
  state.next_trace = r.get<std::uint64_t>();
  state.next_check = r.get<std::uint64_t>();
  return state;
}

void write_result(ByteWriter& w, const RunResult& result) {
  write_accumulated(w, result);
  w.put(static_cast<std::uint8_t>(result.stop_reason));
  w.put_bool(result.reproducible);
  w.put(result.discarded_batches);
  w.put(result.elapsed_s);
  w.put(result.threads);
  w.put<std::uint64_t>(result.tokens);
  w.put(result.scratch_growths);
}

RunResult read_result(ByteReader& r) {
  RunResult result;
  read_accumulated(r, result);
  const auto reason = r.get<std::uint8_t>();
  if (reason > 4) throw DecodeError("stop reason out of range");
  result.stop_reason = static_cast<StopReason>(reason);
  result.reproducible = r.get_bool();
  result.discarded_batches = r.get<std::uint64_t>();
  result.elapsed_s = r.get<double>();
  result.threads = r.get<int>();
  result.tokens = r.get<std::uint64_t>();
  result.scratch_growths = r.get<std::uint64_t>();
  return result;
}

std::string encode_checkpoint(const CheckpointHeader& header, const PipelineState& state) {
  ByteWriter payload;
  write_identity(payload, header.identity);
  payload.put_string(header.config);
  payload.put(header.samples_csv_bytes);
  payload.put_string(header.samples_csv_sha256);
  write_state(payload, state);
  ByteWriter file;
  for (char c : kMagic) file.put(c);
  file.put(kCheckpointVersion);
  file.put<std::uint64_t>(payload.bytes().size());
  std::string out = file.take() + payload.bytes() + sha256_hex(payload.bytes());
  return out;
}

Checkpoint decode_checkpoint(std::string_view bytes) {
  ByteReader head(bytes);
  for (char c : kMagic) {
    if (head.get<char>() != c) throw DecodeError("not a servolife checkpoint (bad magic)");
  }
  const auto version = head.get<std::uint32_t>();
  if (version != kCheckpointVersion) {
    throw DecodeError(fmt::format("checkpoint version {}, this servolife reads version {}", version,
                                  kCheckpointVersion));
  }
  const auto size = head.get<std::uint64_t>();
  const std::size_t offset = kMagic.size() + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (bytes.size() != offset + size + kDigestChars) {
    throw DecodeError(fmt::format("truncated or padded: {} bytes, the header says {}", bytes.size(),
                                  offset + size + kDigestChars));
  }
  const std::string_view payload = bytes.substr(offset, size);
  if (sha256_hex(payload) != bytes.substr(offset + size)) {
    throw DecodeError("checksum mismatch (the file is corrupt)");
  }
  ByteReader r(payload);
  Checkpoint c;
  c.header.identity = read_identity(r);
  c.header.config = r.get_string();
  c.header.samples_csv_bytes = r.get<std::uint64_t>();
  c.header.samples_csv_sha256 = r.get_string();
  c.state = read_state(r);
  r.expect_end();
  return c;
}

std::filesystem::path checkpoint_path(const std::filesystem::path& dir) {
  return dir / "checkpoint.bin";
}

void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      const PipelineState& state) {
  write_file_atomic(path, encode_checkpoint(header, state));
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string bytes = read_text_file(path, "checkpoint");
  try {
    return decode_checkpoint(bytes);
  } catch (const DecodeError& e) {
    throw InputError(
        fmt::format("{}: cannot resume from this checkpoint: {}", path.string(), e.what()));
  }
}

}  // namespace servolife
