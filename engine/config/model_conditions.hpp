#pragma once
// The cross-field conditions of the model's inputs, one row each with one predicate and one
// message. Three paths evaluate the same rows: validate() on the config's fixed values (the
// error names the row's key), validate_sampled_inputs() at the corners of the uncertain
// inputs' sampled ranges (engine/config/config.hpp), and the life evaluator on every sample
// (sampled_model_violation). Single-field ranges are checked where each value is read.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace servolife {

struct SampleModel;
struct UncertainInput;

struct ModelCondition {
  // Every config key the predicate reads, directly or through a derived value (then the
  // derived key and its primaries): a row whose keys hold no uncertain input cannot change
  // from sample to sample.
  std::vector<std::string_view> keys;
  // The key a fixed config's error names (for most rows a constant).
  std::string_view (*key)(const SampleModel& m);
  bool (*holds)(const SampleModel& m);
  // What is wrong, in the config's units, with the paper's equation and what is allowed.
  std::string (*message)(const SampleModel& m);
  // False for a condition of the step commands alone (the linear model of Eqs. 11-12): the
  // life model does not use it, so the corner and per-sample checks skip it.
  bool sampled = true;
};

// The table, in the order a fixed config is checked (the first violated row is reported).
const std::vector<ModelCondition>& model_conditions();

// Bit i stands for row i of model_conditions().
using ConditionMask = std::uint32_t;
inline constexpr ConditionMask kAllConditions = ~ConditionMask{0};

// The sampled rows that involve one of `inputs` (the only rows a sample can break once the
// fixed values hold).
ConditionMask conditions_of(const std::vector<UncertainInput>& inputs);

// The message of the first sampled row of m.conditions that `m` violates; empty when all hold.
std::string sampled_model_violation(const SampleModel& m);

}  // namespace servolife
