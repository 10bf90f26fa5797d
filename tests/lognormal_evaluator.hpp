#pragma once
// A cheap evaluator with known statistics for pipeline tests (test_pipeline, test_checkpoint,
// test_mpi_run).
#include <cmath>
#include <cstdint>
#include <span>

#include <boost/math/distributions/normal.hpp>

#include "engine/mc/pipeline.hpp"
#include "engine/mc/random_streams.hpp"

namespace servolife::test {

// life = exp(mu + s1 z(u0) + s2 z2), z2 from the sample's erosion stream, so life is
// lognormal(mu, sqrt(s1^2 + s2^2)); clamping if u1 < 0.3, else erosion; class 6 + floor(3 u1).
// Lives >= the horizon are reported censored (as a physics evaluator simulating up to H).
class LognormalEvaluator final : public BatchEvaluator {
 public:
  static constexpr double kMu = 9.210340371976184;  // ln 10000
  static constexpr double kS1 = 0.4;
  static constexpr double kS2 = 0.3;  // total sigma 0.5
  explicit LognormalEvaluator(double horizon) : horizon_(horizon) {}
  std::size_t dimensions() const override { return 2; }
  void evaluate(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                std::span<SampleResult> out, BatchScratch& scratch) const override {
    const boost::math::normal_distribution<> z;
    std::span<double> log_life = scratch.doubles(0, out.size());
    for (std::size_t r = 0; r < out.size(); ++r) {
      SampleRng rng = make_rng(seed, first + r, Stream::erosion_particles);
      log_life[r] = kMu + kS1 * boost::math::quantile(z, u[2 * r]) +
                    kS2 * boost::math::quantile(z, uniform_open(rng));
    }
    for (std::size_t r = 0; r < out.size(); ++r) {
      const double life = std::exp(log_life[r]);
      const double u1 = u[2 * r + 1];
      if (life >= horizon_) {
        out[r] = {horizon_, FailureMode::none, true, 0};
      } else {
        out[r] = {life, u1 < 0.3 ? FailureMode::clamping : FailureMode::erosion, false,
                  6 + static_cast<std::int32_t>(3 * u1)};
      }
    }
  }

 private:
  double horizon_;
};

}  // namespace servolife::test
