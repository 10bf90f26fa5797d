#pragma once
// A deterministic, mergeable streaming quantile sketch for lives: a fixed log-spaced histogram
// with exact integer counts and, per bin, the exact smallest and largest value it holds.
// Bins: 0 holds the values <= 0 (the zero-life atom: lives are >= 0), 1 the values in
// (0, lower), b = 2..K+1 cover [e_{b-2}, e_{b-1}) with e_k = lower * g^k, g = 1 + relative_width
// (K = ceil(ln(upper/lower) / ln g)), and K+2 the values at or above e_K (>= upper).
//
// Point masses are exact: a bin whose values are all equal (the zero lives, a whole-flight tie
// alone in its bin) has min = max, so every rank in it returns that value exactly; the smallest
// and the largest value of every bin are exact order statistics too.
// Error bound: the value returned for rank k lies in [min_b, max_b] of the bin b that holds the
// true k-th order statistic x_(k), and value_at_rank() returns that bracket. For values inside
// [lower, upper) max_b / min_b < g, so |x_hat - x_(k)| / x_(k) < g - 1 = relative_width (1e-3
// by default). rank_of(x) returns the number of values <= x with a bracket [lower, upper] that
// holds it exactly (exact unless min_b <= x < max_b in x's bin).
// Memory: (K + 3) x (count, min, max) + (K + 1) edges; the default [1, 1e9] flights at 1e-3 is
// K = 20,734 bins, ~660 kB, whatever the number of samples. Counts are integers and min/max are
// order-independent, so merging is exact and order-independent.
#include <cstdint>
#include <span>
#include <vector>

namespace servolife {

class ByteWriter;
class ByteReader;

struct SketchSettings {
  double lower = 1.0;            // flights; positive values below go to the underflow bin
  double upper = 1.0e9;          // flights; values at or above (the top edge) overflow
  double relative_width = 1e-3;  // g - 1
  bool operator==(const SketchSettings&) const = default;
};

class QuantileSketch {
 public:
  // Throws std::invalid_argument unless 0 < lower < upper and 0 < relative_width <= 1.
  explicit QuantileSketch(SketchSettings settings = {});

  const SketchSettings& settings() const { return settings_; }
  std::uint32_t bins() const { return bins_; }  // K (inner bins)

  // Bin index of x (0: x <= 0, 1: underflow, K + 2: overflow); x must not be NaN. Pure.
  std::uint32_t bin_of(double x) const;
  // True iff bin_of(x) == b, from the stored edges (cheap: no logarithm).
  bool in_bin(double x, std::uint32_t b) const;

  void add(double x) { add_to_bin(bin_of(x), x); }
  void add_to_bin(std::uint32_t bin, double x);  // bin must be bin_of(x)
  // Many values with their precomputed bins (bins[k] == bin_of(values[k])).
  void add_bins(std::span<const std::uint32_t> bins, std::span<const double> values);
  void merge(const QuantileSketch& other);  // same settings required

  std::uint64_t count() const { return total_; }
  std::uint64_t count_in(std::uint32_t b) const { return bins_data_[b].count; }
  std::uint64_t zeros() const { return bins_data_[0].count; }  // values <= 0, exactly
  double min() const;                                          // +inf when empty
  double max() const;                                          // -inf when empty

  // The k-th smallest value (1 <= k <= count()): an estimate (geometric interpolation between
  // the bin's min and max) and the bin's min and max, which bracket the true order statistic
  // (lower == upper: the value is exact).
  struct RankValue {
    double value;
    double lower;
    double upper;
  };
  RankValue value_at_rank(std::uint64_t k) const;
  // Where rank k lies: its bin and its position j (1-based) among the bin's values.
  struct RankPlace {
    std::uint32_t bin;
    std::uint64_t j;
  };
  RankPlace place_of_rank(std::uint64_t k) const;

  // Number of values <= x: an interpolated estimate and the exact bracket.
  struct RankBracket {
    double estimate;
    std::uint64_t lower;
    std::uint64_t upper;
  };
  RankBracket rank_of(double x) const;

  // A coarse histogram for reports: `per_decade` log bins per decade over [lower, upper),
  // plus rows for the zeros, the underflow and the overflow (edges: the sketch's, merged).
  struct HistogramBin {
    double lower;
    double upper;
    std::uint64_t count;
  };
  std::vector<HistogramBin> histogram(int per_decade) const;

  bool operator==(const QuantileSketch& other) const;

  // Exact binary form (engine/util/byte_io.hpp): settings, non-empty bins with count, min and max,
  // the total. deserialize() throws DecodeError for malformed or inconsistent bytes.
  void serialize(ByteWriter& w) const;
  static QuantileSketch deserialize(ByteReader& r);

 private:
  struct Bin {
    std::uint64_t count = 0;
    double lo = 0.0;  // smallest value in the bin (valid when count > 0)
    double hi = 0.0;  // largest
  };
  static constexpr std::uint32_t kGroup = 128;  // bins per partial-sum group (rank queries)
  double interpolate(const Bin& bin, std::uint64_t j) const;
  std::uint64_t count_before(std::uint32_t b) const;

  SketchSettings settings_;
  double log_g_;
  std::uint32_t bins_;
  std::vector<double> edges_;                // e_0 .. e_K
  std::vector<Bin> bins_data_;               // K + 3 bins
  std::vector<std::uint64_t> group_counts_;  // sums over kGroup consecutive bins
  std::uint64_t total_ = 0;
};

}  // namespace servolife
