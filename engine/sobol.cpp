#include "engine/sobol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <boost/random/uniform_int_distribution.hpp>

#include "engine/mpi_run.hpp"
#include "engine/random_streams.hpp"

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
    const std::uint64_t variant = (first + k) / base_;  // 0: A, 1: B, 2 + i: AB_i
    const std::uint64_t j0 = (first + k) % base_;
    const std::size_t len =
        static_cast<std::size_t>(std::min<std::uint64_t>(out.size() - k, base_ - j0));
    for (std::size_t r = 0; r < len; ++r) {
      const double* a = ab_.data() + (j0 + r) * 2 * d;  // A_j, then B_j at a + d
      double* p = points.data() + (k + r) * d;
      for (std::size_t i = 0; i < d; ++i) {
        const bool from_b = variant == 1 || (variant >= 2 && i == variant - 2);
        p[i] = from_b ? a[d + i] : a[i];
      }
    }
    // Row k is sample j0 + r of the model: the same streams for A_j, B_j and AB_i,j.
    model_.evaluate(seed, j0, points.subspan(k * d, len * d), out.subspan(k, len), scratch);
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
  double sum = 0.0;
  for (std::uint32_t j : rows) sum += fa[j] + fb[j];
  e.mean = sum / (2.0 * n);
  double ss = 0.0;
  for (std::uint32_t j : rows) {
    ss += (fa[j] - e.mean) * (fa[j] - e.mean) + (fb[j] - e.mean) * (fb[j] - e.mean);
  }
  e.variance = rows.size() > 0 ? ss / (2.0 * n - 1.0) : 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double cov = 0.0;
  for (std::uint32_t j : rows) cov += (fa[j] - e.mean) * (fb[j] - e.mean);
  e.streams = e.variance > 0.0 ? cov / n / e.variance : nan;
  for (std::size_t i = 0; i < d; ++i) {
    const double* fab = f.data() + (2 + i) * base;
    double first = 0.0;
    double total = 0.0;
    for (std::uint32_t j : rows) {
      first += (fb[j] - e.mean) * (fab[j] - fa[j]);  // Saltelli 2010 (b)
      total += (fa[j] - fab[j]) * (fa[j] - fab[j]);  // Jansen
    }
    const bool ok = e.variance > 0.0;
    e.first.push_back(ok ? first / n / e.variance : nan);
    e.total.push_back(ok ? total / (2.0 * n) / e.variance : nan);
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
  // B10 of the A sample: the order statistic X_(k), k = ceil(N / 10) (run_statistics' rule).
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
  for (std::size_t i = 0; i < d; ++i) {
    SobolIndex idx;
    idx.first = finite(point.first[i]);
    idx.total = finite(point.total[i]);
    std::vector<double> s1, st;
    for (const auto& r : reps) {
      s1.push_back(r.first[i]);
      st.push_back(r.total[i]);
    }
    if (idx.first) idx.first_ci = percentile_interval(std::move(s1), s.confidence);
    if (idx.total) idx.total_ci = percentile_interval(std::move(st), s.confidence);
    result.indices.push_back(idx);
  }
  result.streams.first = finite(point.streams);
  if (result.streams.first) {
    std::vector<double> sw;
    for (const auto& r : reps) sw.push_back(r.streams);
    result.streams.first_ci = percentile_interval(std::move(sw), s.confidence);
  }
  result.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace servolife
