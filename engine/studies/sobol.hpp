#pragma once
// Global sensitivity: Sobol first-order and total-effect indices of one output of a
// BatchEvaluator, by the Saltelli A/B/AB_i design (Saltelli et al. 2010, Comput. Phys. Commun.
// 181:259-270), with the model's intrinsic randomness (everything drawn from make_rng) as one
// more input group W: W_A,j = sample index j, W_B,j = kSobolHistoryOffset + j. The N (d + 3)
// rows k = v N + j (v = 0: A, 1: B, 2 + i: AB_i, d + 2: BA_W, B with A's history) run through
// run_samples; estimators S_i, ST_i (Jansen), S_W, ST_W, S_i|W; percentile-bootstrap intervals
// over the base rows (Stream::sobol_bootstrap). Bit-identical at any thread count.
// docs/methods.md "Global: Sobol indices" gives the design, the estimators and the outputs.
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
