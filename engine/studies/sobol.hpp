#pragma once
// Global sensitivity: Sobol first-order and total-effect indices of one output of a
// BatchEvaluator, by the Saltelli A/B/AB_i design (Saltelli et al. 2010, Comput. Phys. Commun.
// 181:259-270).
//
// Design. N base rows j; a (2d)-dimensional plan (digitally shifted Sobol, or plain Monte
// Carlo) gives row j's point (a_j, b_j) (each in (0,1)^d). The model's intrinsic randomness
// (particles, Markov history, sticking draws: everything it draws from make_rng(seed, index,
// ...)) is one more input group W, keyed by the sample index the row is evaluated as:
// W_A,j = index j, W_B,j = index kSobolHistoryOffset + j (disjoint from every A index, the
// same for any N, thread count or batch schedule). The N (d + 3) evaluations are pipeline rows
// k = v N + j, run through run_samples by SaltelliEvaluator:
//   v = 0      A_j     = (a_j, W_A,j)
//   v = 1      B_j     = (b_j, W_B,j)
//   v = 2 + i  AB_i,j  = (a_j with coordinate i from b_j, W_A,j)
//   v = d + 2  BA_W,j  = (b_j, W_A,j)   (B with A's history: W's column of the design)
// A batch of consecutive rows k maps to consecutive base rows, so this needs no change to the
// evaluator interface (a batch that crosses a variant boundary is split in two calls).
//
// Estimators, with f centred at the pooled mean m of f(A) and f(B), V their variance (2N - 1):
//   S_i  = (1/N) Σ_j f(B)_j (f(AB_i)_j - f(A)_j) / V      (Saltelli 2010, Table 2 (b))
//   ST_i = (1/2N) Σ_j (f(A)_j - f(AB_i)_j)² / V           (Jansen 1999; Saltelli 2010 (f))
//   S_W  = (1/N) Σ_j f(A)_j (f(BA_W)_j - f(B)_j) / V      (the same, A and B swapped)
//   ST_W = (1/2N) Σ_j (f(B)_j - f(BA_W)_j)² / V
//   S_i|W = (1/N) Σ_j f(BA_W)_j (f(AB_i)_j - f(A)_j) / V  (fixed-history index)
// B_j and AB_i,j share only x_i, so S_i is the classical Var(E[Y | x_i]) / V; A_j and AB_i,j
// differ only in x_i, so ST_i = E[Var(Y | x_~i, W)] / V is the classical total effect (it
// includes x_i's interactions with W). BA_W,j shares (x_i, W) with AB_i,j and W with A_j, so
// S_i|W = (Var E[Y | x_i, W] - Var E[Y | W]) / V = S_i + S_iW: x_i's first-order effect with
// the history held common, its main effect plus its interaction with the history (what this
// code reported as S_i before W had its own column). For a model without intrinsic
// randomness f(BA_W) = f(B) bit for bit: S_W = ST_W = 0 and S_i|W = S_i exactly.
// Bootstrap: B replicates resample the N base rows with replacement (replicate b from
// make_rng(seed, b, Stream::sobol_bootstrap)); intervals are the percentile intervals at the
// run's confidence. Everything after run_samples is serial or per-replicate, so results are
// bit-identical at any thread count.
//
// Outputs of the life model: life (min(life, horizon)), log_life = ln(life + 1) (the + 1
// flight keeps lives of 0, valves failed when new, finite), and b10_indicator =
// 1{life <= B10 of the A sample} (B10 the order statistic X_(ceil(N/10)) of f(A)): its indices
// are those of the probability of failure by the B10 life.
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/mc/pipeline.hpp"
#include "engine/mc/sampling_plan.hpp"

namespace servolife {

// The sample index of B_j's intrinsic randomness is kSobolHistoryOffset + j (A_j's is j).
inline constexpr std::uint64_t kSobolHistoryOffset = std::uint64_t{1} << 32;

enum class SobolOutput : std::uint8_t { life, log_life, b10_indicator };
std::string_view to_string(SobolOutput o);
std::optional<SobolOutput> sobol_output_from(std::string_view name);

struct SobolSettings {
  std::uint64_t base = 4096;      // N base rows
  std::uint32_t bootstrap = 500;  // B replicates (0: no intervals)
  SobolOutput output = SobolOutput::life;
  PlanKind plan = PlanKind::sobol;  // of the (2d)-dimensional A|B plan: sobol or monte_carlo
  std::uint64_t seed = 1;
  int threads = 0;
  std::size_t batch_size = 1024;
  double confidence = 0.90;  // of the bootstrap intervals
  double horizon = std::numeric_limits<double>::infinity();
  double output_offset = 0.0;        // y = SampleResult.life + offset (analytic models)
  std::string config_sha256;         // RunSettings::config_sha256 (the MPI ranks agree on it)
  ProgressSink* progress = nullptr;  // of the design's run; never influences the result
};

// The Saltelli rows as a BatchEvaluator of 0 plan dimensions (its points come from the A|B
// matrix). `ab` is N x 2d row-major; it and `model` must outlive the evaluator.
class SaltelliEvaluator final : public BatchEvaluator {
 public:
  static constexpr std::size_t kScratchSlot = 32;  // its BatchScratch buffer (the model's: < 32)
  SaltelliEvaluator(const BatchEvaluator& model, std::span<const double> ab, std::uint64_t base);
  std::size_t dimensions() const override { return 0; }
  void evaluate(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                std::span<SampleResult> out, BatchScratch& scratch) const override;
  std::uint64_t rows() const { return base_ * (model_.dimensions() + 3); }

 private:
  const BatchEvaluator& model_;
  std::span<const double> ab_;
  std::uint64_t base_;
};

// The A|B matrix: N points of the (2d)-dimensional plan, row-major.
std::vector<double> saltelli_base_points(PlanKind plan, std::size_t d, std::uint64_t base,
                                         std::uint64_t seed);

struct SobolEstimates {
  double mean = 0.0;
  double variance = 0.0;
  std::vector<double> first;          // S_i, classical (NaN when the variance is 0)
  std::vector<double> total;          // ST_i
  std::vector<double> fixed_history;  // S_i|W = S_i + S_iW
  double streams_first = 0.0;         // S_W
  double streams_total = 0.0;         // ST_W
};
// Estimates from outputs f[v N + j] over the base rows `rows` (with repetition: a bootstrap).
SobolEstimates saltelli_estimates(std::span<const double> f, std::uint64_t base, std::size_t d,
                                  std::span<const std::uint32_t> rows);

struct SobolInterval {
  double lower = 0.0;
  double upper = 0.0;
};

struct SobolIndex {
  std::optional<double> first, total;  // nullopt when the output has no variance
  std::optional<SobolInterval> first_ci, total_ci;
  std::optional<double> fixed_history;  // S_i|W (inputs only)
  std::optional<SobolInterval> fixed_history_ci;
};

struct SobolResult {
  std::vector<SobolIndex> indices;
  SobolIndex streams;                   // S_W and ST_W of the intrinsic randomness W
  double mean = 0.0;                    // of the output over A and B
  double variance = 0.0;                // V
  std::optional<double> b10_threshold;  // b10_indicator: the B10 of the A sample
  std::uint64_t evaluations = 0;
  std::uint32_t bootstrap_used = 0;  // replicates with V > 0
  double elapsed_s = 0.0;
  int threads = 0;
};

// Run the design through run_samples and estimate. Throws std::invalid_argument for bad
// settings; evaluator exceptions propagate (SampleError: its index is the base row).
SobolResult sobol_analysis(const BatchEvaluator& model, const SobolSettings& s);

// The output transform of the raw values (life or y), in place; returns the B10 threshold of
// b10_indicator.
std::optional<double> transform_outputs(std::span<double> f, std::uint64_t base,
                                        SobolOutput output);

}  // namespace servolife
