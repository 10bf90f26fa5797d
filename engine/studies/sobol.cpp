#include "engine/studies/sobol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <boost/random/uniform_int_distribution.hpp>

#include "engine/mc/mpi_run.hpp"
#include "engine/mc/random_streams.hpp"

namespace servolife {

std::string_view to_string(SobolOutput o) {
  switch (o) {
    case SobolOutput::life:
      return "life";
    case SobolOutput::log_life:
      return "log_life";
    case SobolOutput::b10_indicator:
      return "b10_indicator";
  }
  return "life";
}

std::optional<SobolOutput> sobol_output_from(std::string_view name) {
  for (SobolOutput o : {SobolOutput::life, SobolOutput::log_life, SobolOutput::b10_indicator}) {
    if (to_string(o) == name) return o;
  }
  return std::nullopt;
}

SaltelliEvaluator::SaltelliEvaluator(const BatchEvaluator& model, std::span<const double> ab,
                                     std::uint64_t base)
    : model_(model), ab_(ab), base_(base) {
  if (ab.size() != base * 2 * model.dimensions()) {
    throw std::invalid_argument("SaltelliEvaluator: the A|B matrix must be N x 2d");
  }
}

void SaltelliEvaluator::evaluate(std::uint64_t seed, std::uint64_t first,
                                 std::span<const double> /*u*/, std::span<SampleResult> out,
                                 BatchScratch& scratch) const {
  const std::size_t d = model_.dimensions();
  const std::span<double> points = scratch.doubles(kScratchSlot, out.size() * d);
  std::size_t k = 0;
  while (k < out.size()) {
    // 0: A, 1: B, 2 + i: AB_i, d + 2: BA_W (B's inputs, A's history).
    const std::uint64_t variant = (first + k) / base_;
    const std::uint64_t j0 = (first + k) % base_;
    const std::size_t len =
        static_cast<std::size_t>(std::min<std::uint64_t>(out.size() - k, base_ - j0));
    const bool all_b = variant == 1 || variant == d + 2;
    for (std::size_t r = 0; r < len; ++r) {
      const double* a = ab_.data() + (j0 + r) * 2 * d;  // A_j, then B_j at a + d
      double* p = points.data() + (k + r) * d;
      for (std::size_t i = 0; i < d; ++i) {
        const bool from_b = all_b || (variant >= 2 && variant < d + 2 && i == variant - 2);
        p[i] = from_b ? a[d + i] : a[i];
      }
    }
    // The model's sample index keys its intrinsic randomness W: B's own, every other row A's.
    const std::uint64_t history = variant == 1 ? kSobolHistoryOffset + j0 : j0;
    model_.evaluate(seed, history, points.subspan(k * d, len * d), out.subspan(k, len), scratch);
    k += len;
  }
}

std::vector<double> saltelli_base_points(PlanKind plan, std::size_t d, std::uint64_t base,
                                         std::uint64_t seed) {
  const SamplingPlan ab_plan(plan, 2 * d,
                             base <= SamplingPlan::kMaxLhsBlock ? std::max<std::uint64_t>(base, 1)
                                                                : SamplingPlan::kDefaultLhsBlock);
  std::vector<double> ab(base * 2 * d);
  PlanCursor cursor = ab_plan.cursor();
  cursor.fill(seed, 0, ab);
  return ab;
}

SobolEstimates saltelli_estimates(std::span<const double> f, std::uint64_t base, std::size_t d,
                                  std::span<const std::uint32_t> rows) {
  SobolEstimates e;
  const auto n = static_cast<double>(rows.size());
  const double* fa = f.data();
  const double* fb = f.data() + base;
  const double* fbaw = f.data() + (d + 2) * base;
  double sum = 0.0;
  for (std::uint32_t j : rows) sum += fa[j] + fb[j];
  e.mean = sum / (2.0 * n);
  const double m = e.mean;
  double ss = 0.0;
  for (std::uint32_t j : rows) ss += (fa[j] - m) * (fa[j] - m) + (fb[j] - m) * (fb[j] - m);
  e.variance = rows.size() > 0 ? ss / (2.0 * n - 1.0) : 0.0;
  const bool ok = e.variance > 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double w_first = 0.0;
  double w_total = 0.0;
  for (std::uint32_t j : rows) {
    w_first += (fa[j] - m) * (fbaw[j] - fb[j]);  // B_j and BA_W,j differ only in W
    w_total += (fb[j] - fbaw[j]) * (fb[j] - fbaw[j]);
  }
  e.streams_first = ok ? w_first / n / e.variance : nan;
  e.streams_total = ok ? w_total / (2.0 * n) / e.variance : nan;
  for (std::size_t i = 0; i < d; ++i) {
    const double* fab = f.data() + (2 + i) * base;
    double first = 0.0;
    double total = 0.0;
    double fixed = 0.0;
    for (std::uint32_t j : rows) {
      first += (fb[j] - m) * (fab[j] - fa[j]);       // Saltelli 2010 (b)
      total += (fa[j] - fab[j]) * (fa[j] - fab[j]);  // Jansen
      fixed += (fbaw[j] - m) * (fab[j] - fa[j]);     // the same at A's history
    }
    e.first.push_back(ok ? first / n / e.variance : nan);
    e.total.push_back(ok ? total / (2.0 * n) / e.variance : nan);
    e.fixed_history.push_back(ok ? fixed / n / e.variance : nan);
  }
  return e;
}

std::optional<double> transform_outputs(std::span<double> f, std::uint64_t base,
                                        SobolOutput output) {
  if (output == SobolOutput::log_life) {
    for (double& x : f) x = std::log1p(x);  // ln(life + 1)
    return std::nullopt;
  }
  if (output != SobolOutput::b10_indicator) return std::nullopt;
  // B10 of the A sample: the order statistic X_(k), k = ceil(N / 10) (life_statistics' rule).
  std::vector<double> a(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(base));
  const auto k = static_cast<std::size_t>(std::ceil(0.10 * static_cast<double>(base)));
  const std::size_t rank = std::max<std::size_t>(k, 1) - 1;
  std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(rank), a.end());
  const double threshold = a[rank];
  for (double& x : f) x = x <= threshold ? 1.0 : 0.0;
  return threshold;
}

namespace {

// Percentile interval at `confidence` of the finite values (nullopt with fewer than 2).
std::optional<SobolInterval> percentile_interval(std::vector<double> v, double confidence) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.size() < 2) return std::nullopt;
  std::sort(v.begin(), v.end());
  const double alpha = 1.0 - confidence;
  const auto n = static_cast<double>(v.size());
  const auto lo = static_cast<std::size_t>(std::floor(alpha / 2.0 * n));
  const auto hi = static_cast<std::size_t>(std::ceil((1.0 - alpha / 2.0) * n));
  return SobolInterval{v[std::min(lo, v.size() - 1)],
                       v[std::clamp<std::size_t>(hi, 1, v.size()) - 1]};
}

std::optional<double> finite(double x) {
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}

std::vector<double> run_design(const BatchEvaluator& model, const SobolSettings& s,
                               SobolResult& result) {
  const std::size_t d = model.dimensions();
  const std::vector<double> ab = saltelli_base_points(s.plan, d, s.base, s.seed);
  const SaltelliEvaluator design(model, ab, s.base);
  std::vector<double> f(design.rows());
  RunSettings rs;
  rs.seed = s.seed;
  rs.batch_size = s.batch_size;
  rs.threads = s.threads;
  rs.stopping = StoppingRule::fixed(design.rows());
  rs.horizon = s.horizon;
  rs.trace_confidence = s.confidence;
  rs.config_sha256 = s.config_sha256;
  // In index order from the serial stage, after the accumulator applied the horizon.
  rs.on_sample = [&f, &s](std::uint64_t k, const SampleResult& r) {
    f[k] = r.life + s.output_offset;
  };
  const SamplingPlan no_points(PlanKind::monte_carlo, 0);
  const RunResult run = run_samples_distributed(rs, design, no_points, s.progress);
  result.evaluations = run.accumulator.count();
  result.threads = run.threads;
  return f;
}

}  // namespace

SobolResult sobol_analysis(const BatchEvaluator& model, const SobolSettings& s) {
  const std::size_t d = model.dimensions();
  if (d == 0) throw std::invalid_argument("sobol_analysis: the model has no uncertain inputs");
  if (s.base < 2 || s.base > (std::uint64_t{1} << 31)) {
    throw std::invalid_argument("sobol_analysis: base must be in [2, 2^31]");
  }
  if (s.plan != PlanKind::sobol && s.plan != PlanKind::monte_carlo) {
    throw std::invalid_argument("sobol_analysis: the A|B plan must be sobol or monte_carlo");
  }
  const auto t0 = std::chrono::steady_clock::now();
  SobolResult result;
  std::vector<double> f = run_design(model, s, result);
  result.b10_threshold = transform_outputs(f, s.base, s.output);

  std::vector<std::uint32_t> all(s.base);
  for (std::uint32_t j = 0; j < s.base; ++j) all[j] = j;
  const SobolEstimates point = saltelli_estimates(f, s.base, d, all);
  result.mean = point.mean;
  result.variance = point.variance;

  // Bootstrap replicates, each from its own stream: parallel, but independent of threads.
  std::vector<SobolEstimates> reps(s.bootstrap);
  {
    std::optional<tbb::global_control> limit;
    if (s.threads > 0) {
      limit.emplace(tbb::global_control::max_allowed_parallelism,
                    static_cast<std::size_t>(s.threads));
    }
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, s.bootstrap), [&](const auto& range) {
      std::vector<std::uint32_t> rows(s.base);
      for (std::uint32_t b = range.begin(); b != range.end(); ++b) {
        SampleRng rng = make_rng(s.seed, b, Stream::sobol_bootstrap);
        boost::random::uniform_int_distribution<std::uint32_t> pick(
            0, static_cast<std::uint32_t>(s.base - 1));
        for (auto& j : rows) j = pick(rng);
        reps[b] = saltelli_estimates(f, s.base, d, rows);
      }
    });
  }
  for (const auto& r : reps) result.bootstrap_used += r.variance > 0.0 ? 1 : 0;
  const auto interval_of = [&](auto member, std::size_t i) {
    std::vector<double> v;
    for (const auto& r : reps) v.push_back(member(r, i));
    return percentile_interval(std::move(v), s.confidence);
  };
  const auto first_of = [](const SobolEstimates& e, std::size_t i) { return e.first[i]; };
  const auto total_of = [](const SobolEstimates& e, std::size_t i) { return e.total[i]; };
  const auto fixed_of = [](const SobolEstimates& e, std::size_t i) { return e.fixed_history[i]; };
  for (std::size_t i = 0; i < d; ++i) {
    SobolIndex idx;
    idx.first = finite(point.first[i]);
    idx.total = finite(point.total[i]);
    idx.fixed_history = finite(point.fixed_history[i]);
    if (idx.first) idx.first_ci = interval_of(first_of, i);
    if (idx.total) idx.total_ci = interval_of(total_of, i);
    if (idx.fixed_history) idx.fixed_history_ci = interval_of(fixed_of, i);
    result.indices.push_back(idx);
  }
  result.streams.first = finite(point.streams_first);
  result.streams.total = finite(point.streams_total);
  if (result.streams.first) {
    result.streams.first_ci =
        interval_of([](const SobolEstimates& e, std::size_t) { return e.streams_first; }, 0);
  }
  if (result.streams.total) {
    result.streams.total_ci =
        interval_of([](const SobolEstimates& e, std::size_t) { return e.streams_total; }, 0);
  }
  result.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace servolife
