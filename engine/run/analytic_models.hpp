#pragma once
// Analytic test models for the Sobol code path, selected by a config's [analytic] table and
// evaluated as BatchEvaluators through the same run_samples pipeline as the life model.
//
// - "ishigami": y = sin x1 + a sin² x2 + b x3⁴ sin x1, x_i ~ uniform(-π, π) (Ishigami &
//   Homma 1990; Saltelli et al. 2008, Sec. 4.9). Exact partial variances: V1 = (1 + bπ⁴/5)²/2,
//   V2 = a²/8, V3 = 0, V13 = 8 b² π⁸ / 225, V = V1 + V2 + V13 (so S1 = 0.3139, S2 = 0.4424,
//   S3 = 0, ST1 = 0.5576, ST2 = 0.4424, ST3 = 0.2437 at a = 7, b = 0.1).
// - "linear": y = Σ c_i x_i with independent x_i of any ParameterDistribution; additive, so
//   S_i = ST_i = c_i² Var(x_i) / Σ c_j² Var(x_j).
// - Optional intrinsic noise (either model): y = f(x) + (σ + τ x_k) Z, Z standard normal from
//   make_rng(seed, sample index, Stream::analytic_noise), independent of x: the model's own
//   randomness W of engine/studies/sobol.hpp. Keys `noise_sd` = σ, `noise_input` = the name of x_k,
//   `noise_slope` = τ. With h = σ + τ x_k, m = E h = σ + τ E x_k, v = Var h = τ² Var x_k and
//   V_i, VT_i the partial variances of f: V = Var f + m² + v, S_i = V_i / V,
//   ST_i = (VT_i + [i = k] v) / V, S_W = m² / V, ST_W = (m² + v) / V, and the fixed-history
//   index (S_i + S_iW) = (V_i + [i = k] v) / V (E Z = 0, E Z² = 1 remove every cross term).
//
// A SampleResult's life must be >= 0, and y may be negative: an analytic evaluator reports
// life = y - y_min (y_min: the model's minimum over the plan's box, u in [2^-53, 1 - 2^-53]),
// uncensored, mode erosion, class 0. offset() = y_min gives y back; Sobol indices do not depend
// on the shift. These results are model outputs, not lives: only `servolife sobol` runs them.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "distributions/parameter_distribution.hpp"
#include "engine/config/monte_carlo.hpp"
#include "engine/mc/pipeline.hpp"

namespace servolife {

enum class AnalyticKind : std::uint8_t { ishigami, linear };

struct AnalyticInput {
  std::string name;  // "x1", ... (ishigami) or as given (linear)
  ParameterDistribution distribution;
  double coefficient = 1.0;  // c_i (linear)
};

struct AnalyticNoise {
  double sd = 0.0;                   // σ [unit of y]
  std::optional<std::size_t> input;  // k: the input scaling the noise
  double slope = 0.0;                // τ [unit of y / unit of x_k]
  bool active() const { return sd != 0.0 || slope != 0.0; }
};

struct AnalyticConfig {
  std::string source;
  std::string sha256;
  AnalyticKind kind = AnalyticKind::ishigami;
  double a = 7.0;  // Ishigami a [-]
  double b = 0.1;  // Ishigami b [-]
  std::vector<AnalyticInput> inputs;
  AnalyticNoise noise;
  MonteCarloSettings monte_carlo;  // seed, confidence, batch_size (samples/plan unused)
};

// The analytic config in `text` if it has an [analytic] table (nullopt otherwise: a life-model
// config). Reads [analytic] and the optional [monte_carlo]; any other key is an error.
// Throws InputError.
std::optional<AnalyticConfig> read_analytic_config(std::string_view text, const std::string& name);

// Exact first-order and total indices, in input order, the fixed-history index S_i + S_iW
// and the noise's own S_W, ST_W (0 without noise).
struct ExactIndices {
  std::vector<double> first;
  std::vector<double> total;
  std::vector<double> fixed_history;
  double streams_first = 0.0;
  double streams_total = 0.0;
};
ExactIndices exact_indices(const AnalyticConfig& c);

class AnalyticEvaluator final : public BatchEvaluator {
 public:
  explicit AnalyticEvaluator(AnalyticConfig config);
  std::size_t dimensions() const override { return config_.inputs.size(); }
  void evaluate(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                std::span<SampleResult> out, BatchScratch& scratch) const override;
  double offset() const { return offset_; }       // y = life + offset
  double value(std::span<const double> x) const;  // y at input values x

 private:
  AnalyticConfig config_;
  double offset_ = 0.0;
  ParameterDistribution standard_normal_ = ParameterDistribution::normal(0.0, 1.0);
};

}  // namespace servolife
