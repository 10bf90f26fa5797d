#pragma once
// The data behind the paper's figures, computed from a config by servolife's models: the
// nominal step response (Fig. 3) and the degradation curves (Figs. 10, 14-17, 21-23). Shared
// by the `step` and `curves` commands and the report.
#include <optional>
#include <string>
#include <vector>

#include "engine/config/config.hpp"
#include "models/class_life.hpp"
#include "models/failure_criteria.hpp"

namespace servolife {

// The step response at `current` [A] (empty: the config's demand current).
struct NominalStep {
  Demand demand;
  StepResponse response;
};
// At most `max_points` samples of a series for printing (step --json/--csv, the report's
// chart): every stride-th sample from t = 0, and the last one. The metrics are always those
// of the full series.
inline constexpr std::size_t kMaxPrintedSamples = 20001;
struct PrintedIndices {
  std::vector<std::size_t> index;  // 0, stride, 2 stride, ..., and n - 1
  std::size_t stride = 1;          // 1: every sample
};
PrintedIndices printed_indices(std::size_t n, std::size_t max_points = kMaxPrintedSamples);
// The entries of `v` at `p.index`.
std::vector<double> printed(const std::vector<double>& v, const PrintedIndices& p);
struct PrintedSeries {
  PressureSeries series;
  std::size_t stride = 1;  // 1: every sample
};
PrintedSeries decimate(const PressureSeries& s, std::size_t max_points = kMaxPrintedSamples);

NominalStep nominal_step(const Config& c, const std::optional<double>& current,
                         ValveModel model = ValveModel::nonlinear);

// One curve: x and y with their labels (units in brackets) and the figure it reproduces.
struct Curve {
  std::string figure;
  std::string x_label, y_label;
  std::vector<double> x, y;
};

// The curves each degradation model offers: "erosion" (offset, diameter, concentration,
// class), "clamping" (diameter, concentration, class), "gain" (spacing, erosion-length).
const std::vector<std::string>& curve_kinds(const std::string& model);

// `model` vs `vs` at the contamination class `class_code` (erosion, clamping). InputError if
// `vs` is not one of curve_kinds(model) or the config lacks what the curve needs.
Curve degradation_curve(const DegradationModel& m, int class_code, const std::string& model,
                        const std::string& vs);

}  // namespace servolife
