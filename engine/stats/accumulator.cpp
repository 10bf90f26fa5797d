#include "engine/stats/accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/util/byte_io.hpp"

namespace servolife {

void Moments::merge(const Moments& other) {
  if (other.n == 0) return;
  if (n == 0) {
    *this = other;
    return;
  }
  // Chan, Golub & LeVeque (1979), pairwise update of mean and M2.
  const double na = static_cast<double>(n);
  const double nb = static_cast<double>(other.n);
  const double nt = na + nb;
  const double d = other.mean - mean;
  mean += d * (nb / nt);
  m2 += other.m2 + d * d * (na * nb / nt);
  n += other.n;
}

double Moments::variance() const {
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  return m2 / static_cast<double>(n - 1);
}

double Moments::standard_error() const {
  return std::sqrt(variance() / static_cast<double>(n));
}

void BatchSummary::clear() {
  moments = {};
  modes = {};
  lives.clear();
  failure_modes.clear();
  bins.clear();
  classes.clear();
}

Accumulator::Accumulator(AccumulatorSettings settings)
    : settings_(settings), sketch_(settings.sketch) {
  if (!(settings.horizon > 0.0)) throw std::invalid_argument("Accumulator: horizon must be > 0");
}

namespace {

[[noreturn]] void contract_violation(const SampleResult& r, const char* what) {
  throw std::logic_error(std::string("evaluator contract: ") + what +
                         " (life = " + std::to_string(r.life) +
                         ", mode = " + std::to_string(static_cast<int>(r.mode)) +
                         ", censored = " + (r.censored ? "true" : "false") + ")");
}

// Validate one result and apply the horizon H in place.
void censor(SampleResult& r, double H) {
  if (std::isnan(r.life) || r.life < 0.0) contract_violation(r, "life must be >= 0");
  if (static_cast<int>(r.mode) > 2) contract_violation(r, "unknown failure mode");
  if (r.censored) {
    if (r.life < H) contract_violation(r, "a censored sample must have life >= horizon");
    if (r.mode != FailureMode::none) contract_violation(r, "a censored sample has mode none");
    r.life = H;
    return;
  }
  if (r.mode == FailureMode::none) contract_violation(r, "a failure needs a failure mode");
  if (r.life >= H) {  // failed after the horizon: not observed
    r.life = H;
    r.censored = true;
    r.mode = FailureMode::none;
  }
}

}  // namespace

void Accumulator::summarize(std::span<SampleResult> results, BatchSummary& out) const {
  out.clear();
  for (SampleResult& r : results) {
    censor(r, settings_.horizon);
    out.moments.add(r.life);
    ++out.modes[static_cast<std::size_t>(r.mode)];
    if (r.censored) continue;
    out.lives.push_back(r.life);
    out.failure_modes.push_back(r.mode);
    out.bins.push_back(sketch_.bin_of(r.life));
    auto it = std::find_if(out.classes.begin(), out.classes.end(),
                           [&](const auto& c) { return c.failure_class == r.failure_class; });
    if (it == out.classes.end()) {
      out.classes.push_back({r.failure_class, {}});
      it = out.classes.end() - 1;
    }
    ++it->counts[static_cast<std::size_t>(r.mode)];
  }
}

void Accumulator::merge_batch(const BatchSummary& summary) {
  moments_.merge(summary.moments);
  for (std::size_t m = 0; m < 3; ++m) modes_[m] += summary.modes[m];
  for (const auto& c : summary.classes) {
    auto& mine = class_counts_[c.failure_class];
    mine[0] += c.counts[0];
    mine[1] += c.counts[1];
  }
  sketch_.add_bins(summary.bins, summary.lives);
  if (exact_) {
    const std::size_t needed = lives_.size() + summary.lives.size();
    if (needed > settings_.exact_storage_cap) {
      // Before inserting: the store never holds (nor grows for) more than the cap (peak memory:
      // docs/performance.md "Memory bound", tests/test_resource_bounds.cpp).
      drop_exact();
      return;
    }
    lives_.insert(lives_.end(), summary.lives.begin(), summary.lives.end());
    lives_mode_.insert(lives_mode_.end(), summary.failure_modes.begin(),
                       summary.failure_modes.end());
  }
}

void Accumulator::add(SampleResult result) {
  BatchSummary s;
  summarize(std::span<SampleResult>(&result, 1), s);
  merge_batch(s);
}

void Accumulator::merge(const Accumulator& other) {
  if (!(settings_ == other.settings_)) {
    throw std::invalid_argument("Accumulator::merge: different settings");
  }
  moments_.merge(other.moments_);
  for (std::size_t m = 0; m < 3; ++m) modes_[m] += other.modes_[m];
  for (const auto& [cls, counts] : other.class_counts_) {
    auto& mine = class_counts_[cls];
    mine[0] += counts[0];
    mine[1] += counts[1];
  }
  sketch_.merge(other.sketch_);
  if (exact_ && other.exact_ &&
      lives_.size() + other.lives_.size() <= settings_.exact_storage_cap) {
    lives_.insert(lives_.end(), other.lives_.begin(), other.lives_.end());
    lives_mode_.insert(lives_mode_.end(), other.lives_mode_.begin(), other.lives_mode_.end());
  } else {
    drop_exact();
  }
}

void Accumulator::drop_exact() {
  exact_ = false;
  lives_.clear();
  lives_.shrink_to_fit();
  lives_mode_.clear();
  lives_mode_.shrink_to_fit();
}

namespace {

void put_moments(ByteWriter& w, const Moments& m) {
  w.put(m.n);
  w.put(m.mean);
  w.put(m.m2);
}

Moments get_moments(ByteReader& r) {
  Moments m;
  m.n = r.get<std::uint64_t>();
  m.mean = r.get<double>();
  m.m2 = r.get<double>();
  return m;
}

std::vector<std::uint8_t> mode_bytes(std::span<const FailureMode> modes) {
  std::vector<std::uint8_t> out(modes.size());
  for (std::size_t k = 0; k < modes.size(); ++k) out[k] = static_cast<std::uint8_t>(modes[k]);
  return out;
}

// Failure modes of failures only: erosion or clamping.
void get_failure_modes(ByteReader& r, std::vector<FailureMode>& out) {
  const std::uint64_t n = r.get_size(1);
  out.resize(n);
  for (auto& m : out) {
    const auto b = r.get<std::uint8_t>();
    if (b > 1) throw DecodeError("failure mode out of range");
    m = static_cast<FailureMode>(b);
  }
}

}  // namespace

void BatchSummary::serialize(ByteWriter& w) const {
  put_moments(w, moments);
  for (std::uint64_t c : modes) w.put(c);
  w.put_vector(lives);
  w.put_vector(mode_bytes(failure_modes));
  w.put_vector(bins);
  w.put<std::uint64_t>(classes.size());
  for (const auto& c : classes) {
    w.put(c.failure_class);
    w.put(c.counts[0]);
    w.put(c.counts[1]);
  }
}

void BatchSummary::deserialize_into(ByteReader& r, BatchSummary& out) {
  out.clear();
  out.moments = get_moments(r);
  for (auto& c : out.modes) c = r.get<std::uint64_t>();
  const std::uint64_t n = r.get_size(sizeof(double));
  out.lives.resize(n);
  for (auto& v : out.lives) v = r.get<double>();
  get_failure_modes(r, out.failure_modes);
  const std::uint64_t nb = r.get_size(sizeof(std::uint32_t));
  out.bins.resize(nb);
  for (auto& b : out.bins) b = r.get<std::uint32_t>();
  const std::uint64_t nc = r.get_size(sizeof(std::int32_t) + 2 * sizeof(std::uint64_t));
  out.classes.resize(nc);
  for (auto& c : out.classes) {
    c.failure_class = r.get<std::int32_t>();
    c.counts[0] = r.get<std::uint64_t>();
    c.counts[1] = r.get<std::uint64_t>();
  }
  if (out.failure_modes.size() != n || out.bins.size() != n || out.modes[0] + out.modes[1] != n ||
      out.modes[0] + out.modes[1] + out.modes[2] != out.moments.n) {
    throw DecodeError("batch summary counts are inconsistent");
  }
}

void Accumulator::serialize(ByteWriter& w) const {
  w.put(settings_.horizon);
  w.put(settings_.exact_storage_cap);
  put_moments(w, moments_);
  for (std::uint64_t c : modes_) w.put(c);
  w.put<std::uint64_t>(class_counts_.size());
  for (const auto& [cls, counts] : class_counts_) {
    w.put(cls);
    w.put(counts[0]);
    w.put(counts[1]);
  }
  w.put_bool(exact_);
  w.put_vector(lives_);
  w.put_vector(mode_bytes(lives_mode_));
  sketch_.serialize(w);
}

Accumulator Accumulator::deserialize(ByteReader& r) {
  AccumulatorSettings s;
  s.horizon = r.get<double>();
  s.exact_storage_cap = r.get<std::uint64_t>();
  if (!(s.horizon > 0.0)) throw DecodeError("accumulator horizon must be > 0");
  Accumulator a(s);
  a.moments_ = get_moments(r);
  for (auto& c : a.modes_) c = r.get<std::uint64_t>();
  const std::uint64_t nc = r.get_size(sizeof(std::int32_t) + 2 * sizeof(std::uint64_t));
  for (std::uint64_t k = 0; k < nc; ++k) {
    const auto cls = r.get<std::int32_t>();
    auto& counts = a.class_counts_[cls];
    counts[0] = r.get<std::uint64_t>();
    counts[1] = r.get<std::uint64_t>();
  }
  a.exact_ = r.get_bool();
  a.lives_ = r.get_vector<double>();
  get_failure_modes(r, a.lives_mode_);
  a.sketch_ = QuantileSketch::deserialize(r);
  a.settings_.sketch = a.sketch_.settings();
  const std::uint64_t failures = a.modes_[0] + a.modes_[1];
  const bool stored_ok = a.exact_ ? a.lives_.size() == failures && a.lives_mode_.size() == failures
                                  : a.lives_.empty() && a.lives_mode_.empty();
  if (failures + a.modes_[2] != a.moments_.n || a.sketch_.count() != failures || !stored_ok ||
      a.class_counts_.size() != nc) {
    throw DecodeError("accumulator counts are inconsistent");
  }
  return a;
}

}  // namespace servolife
