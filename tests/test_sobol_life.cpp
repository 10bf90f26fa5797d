// The classical first-order Sobol index of the life model (issue 19.5) against an independent
// given-data estimate: the correlation ratio Var(E[life | x]) / Var(life) from binned
// conditional means of a plain Monte-Carlo run of the same config (Pearson's η², with its
// (K - 1)/n noise bias removed; Plischke, Borgonovo & Smith 2013). The Saltelli estimator with
// the random history held common between A and B gave the fixed-history index S1 + S1W
// instead: 0.39 against 0.31 for the clearance.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <boost/random/uniform_int_distribution.hpp>
#include <catch2/catch.hpp>

#include "engine/config/config.hpp"
#include "engine/mc/random_streams.hpp"
#include "engine/run/run_setup.hpp"
#include "engine/studies/sobol.hpp"

using namespace servolife;

namespace {

// η² of y given the bin of u (K equal bins of [0, 1]) over the samples `rows`, less the
// expected (K - 1) s_w² / n that the bin means' noise adds to their spread.
double correlation_ratio(const std::vector<double>& y, const std::vector<int>& bin, int bins,
                         const std::vector<std::uint32_t>& rows) {
  std::vector<double> sum(bins, 0.0), sum2(bins, 0.0);
  std::vector<double> count(bins, 0.0);
  double total = 0.0;
  for (std::uint32_t k : rows) {
    sum[bin[k]] += y[k];
    count[bin[k]] += 1.0;
    total += y[k];
  }
  const auto n = static_cast<double>(rows.size());
  const double mean = total / n;
  double between = 0.0;
  for (int b = 0; b < bins; ++b) {
    if (count[b] > 0) between += count[b] * std::pow(sum[b] / count[b] - mean, 2);
  }
  double within = 0.0;
  double all = 0.0;
  for (std::uint32_t k : rows) {
    within += std::pow(y[k] - sum[bin[k]] / count[bin[k]], 2);
    all += std::pow(y[k] - mean, 2);
  }
  const double s_w2 = within / (n - bins);
  return (between - (bins - 1) * s_w2) / all;
}

}  // namespace

TEST_CASE("uq-baseline: classical Sobol S1 of the clearance equals its given-data estimate",
          "[sobol]") {
  const Config c = load_config(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/uq-baseline.toml");
  constexpr std::uint64_t kMc = 40000;
  const PreparedRun run = prepare_run(c, {kMc, std::nullopt, std::nullopt, "monte_carlo"});
  const std::size_t d = run.inputs.size();
  std::size_t ic = d;
  for (std::size_t i = 0; i < d; ++i) {
    if (run.inputs[i].definition->path == "clamping.geometry.clearance_um") ic = i;
  }
  REQUIRE(ic < d);

  // Given data: lives and the clearance's plan coordinate u of a plain Monte-Carlo run.
  std::vector<double> life(kMc);
  RunSettings rs = run.settings;
  rs.on_sample = [&life](std::uint64_t k, const SampleResult& r) { life[k] = r.life; };
  const RunResult mc = run_samples(rs, *run.evaluator, *run.plan);
  REQUIRE(mc.accumulator.count() == kMc);
  std::vector<double> u(kMc * d);
  run.plan->cursor().fill(rs.seed, 0, u);
  constexpr int kBins = 50;  // 800 samples a bin; quantile bins of the clearance
  std::vector<int> bin(kMc);
  for (std::uint64_t k = 0; k < kMc; ++k) {
    bin[k] = std::min(kBins - 1, static_cast<int>(u[k * d + ic] * kBins));
  }
  std::vector<std::uint32_t> rows(kMc);
  for (std::uint32_t k = 0; k < kMc; ++k) rows[k] = k;
  const double eta2 = correlation_ratio(life, bin, kBins, rows);
  // Its standard error: 200 bootstrap replicates of the samples.
  double s = 0.0, s2 = 0.0;
  constexpr int kReps = 200;
  for (int b = 0; b < kReps; ++b) {
    SampleRng rng = make_rng(7, b, Stream::sobol_bootstrap);
    boost::random::uniform_int_distribution<std::uint32_t> pick(0, kMc - 1);
    for (auto& k : rows) k = pick(rng);
    const double e = correlation_ratio(life, bin, kBins, rows);
    s += e;
    s2 += e * e;
  }
  const double se_eta = std::sqrt((s2 - s * s / kReps) / (kReps - 1));

  // Sobol indices of the same config and life output (seed, horizon, streams as `sobol`).
  SobolSettings ss;
  ss.base = 8192;
  ss.bootstrap = 200;
  ss.seed = run.mc.seed;
  ss.batch_size = run.mc.batch_size;
  ss.horizon = c.life.trajectory.horizon;
  ss.confidence = 0.6827;  // ±1 standard error
  const SobolResult r = sobol_analysis(*run.evaluator, ss);
  const SobolIndex& x = r.indices[ic];
  const double se_s1 = (x.first_ci->upper - x.first_ci->lower) / 2.0;
  const double combined = std::hypot(se_eta, se_s1);
  INFO("given-data eta2 " << eta2 << " +- " << se_eta << "; Sobol S1 " << *x.first << " +- "
                          << se_s1 << "; fixed-history S1 " << *x.fixed_history);
  // Within 3 combined standard errors (about 0.06 here; the fixed-history index is 0.08 above).
  CHECK(std::abs(*x.first - eta2) <= 3.0 * combined);
  CHECK(combined < 0.03);  // a check that could fail: the estimators are precise enough
  // The fixed-history index carries the clearance's interaction with the history on top.
  CHECK(*x.fixed_history > *x.first);
}
