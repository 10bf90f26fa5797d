#pragma once
// The uncertain inputs of a Monte-Carlo run: which config keys may carry a distribution
// ([[uncertainty.parameter]] path = "..."), how a sampled value (in that key's unit) is put
// into the per-sample model, and which cached quantities it invalidates.
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "distributions/parameter_distribution.hpp"
#include "engine/toml/reader.hpp"
#include "models/class_life.hpp"
#include "models/trajectory.hpp"

namespace servolife {

struct DerivedDefinition;

// The per-sample model: the degradation model plus the trajectory.
struct SampleModel {
  DegradationModel degradation;
  TrajectoryParams trajectory;
  // e1 as a fraction of h (the paper's "eccentricity 15-20 %"), applied after all inputs so
  // that it follows a sampled clearance; NaN when not given.
  double eccentricity_fraction = std::numeric_limits<double>::quiet_NaN();
  // Derived parameters recomputed from the sample's primaries (engine/config/derived_params.hpp).
  std::vector<const DerivedDefinition*> rederived{};
  // The rows of model_conditions() a sample must be checked against (a ConditionMask,
  // engine/config/model_conditions.hpp): all unless nominal_sample_model narrows them.
  std::uint32_t conditions = ~std::uint32_t{0};
};

// Apply derived inputs after every sampled value is in place (eccentricity_fraction, then the
// derived parameters of `rederived`).
void finish_inputs(SampleModel& m);

// What a parameter feeds, so the engine knows what it must recompute per sample.
enum class InputGroup : std::uint8_t {
  dynamics,        // valve/demand/criteria: kp_crit(Ff1) coefficients
  clamping,        // clamping geometry/materials/flow: the clamping model
  erosion_scale,   // erosion coefficient C: scales the rate
  erosion_size,    // Rosin-Rammler size distribution: particle draws and mass flow
  erosion_kernel,  // jet/geometry/erosion law: the erosion kernel (expensive to build)
  gain,            // pilot gain model: Le,crit(kp_crit)
  life,            // Fmax, wear density, trajectory
};

struct InputDefinition {
  std::string_view path;  // config key path, e.g. "clamping.geometry.clearance_um"
  std::string_view unit;  // unit of the config key (and of the distribution's values)
  Range range;            // values the key allows; a distribution's support must lie inside
  InputGroup group;
  void (*apply)(SampleModel& m, double value);  // value in `unit`
};

// Every config key that may be uncertain.
const std::vector<InputDefinition>& input_definitions();
// nullptr if `path` is not one of them.
const InputDefinition* find_input(std::string_view path);
// The config key an input is another parameterisation of (the input sets it), or "": an
// uncertain clamping.geometry.eccentricity_fraction sets clamping.geometry.eccentricity_um.
std::string_view replaced_key(std::string_view input_path);

// A resolved uncertain input (definition + distribution), in plan-dimension order.
struct UncertainInput {
  const InputDefinition* definition;
  ParameterDistribution distribution;
};

struct UncertainParameter;
// Resolve the config's [[uncertainty.parameter]] list: every path must be a known input
// ("did you mean" otherwise) and every distribution's support must lie in the key's range.
// Throws InputError naming file:line and the path.
std::vector<UncertainInput> resolve_uncertain_inputs(const std::vector<UncertainParameter>& list);

}  // namespace servolife
