#include "engine/quantile_sketch.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/byte_io.hpp"

namespace servolife {

QuantileSketch::QuantileSketch(SketchSettings settings)
    : settings_(settings),
      min_(std::numeric_limits<double>::infinity()),
      max_(-std::numeric_limits<double>::infinity()) {
  if (!(settings.lower > 0.0 && settings.upper > settings.lower && settings.relative_width > 0.0 &&
        settings.relative_width <= 1.0)) {
    throw std::invalid_argument("QuantileSketch: need 0 < lower < upper, 0 < width <= 1");
  }
  log_g_ = std::log1p(settings.relative_width);
  const double k = std::ceil(std::log(settings.upper / settings.lower) / log_g_);
  if (k > 1e8) throw std::invalid_argument("QuantileSketch: too many bins");
  bins_ = static_cast<std::uint32_t>(k);
  edges_.resize(bins_ + 1);
  for (std::uint32_t i = 0; i <= bins_; ++i) {
    edges_[i] = settings.lower * std::exp(static_cast<double>(i) * log_g_);
  }
  counts_.assign(bins_ + 2, 0);
  group_counts_.assign((bins_ + 2 + kGroup - 1) / kGroup, 0);
}

std::uint32_t QuantileSketch::bin_of(double x) const {
  assert(!std::isnan(x));
  if (!(x >= edges_.front())) return 0;
  if (x >= edges_.back()) return bins_ + 1;
  // Guess from the logarithm, then settle against the stored edges so that the bin always
  // satisfies edges_[b - 1] <= x < edges_[b] exactly.
  const double guess = std::floor(std::log(x / settings_.lower) / log_g_);
  std::uint32_t i = static_cast<std::uint32_t>(std::clamp(guess, 0.0, double(bins_ - 1)));
  while (i > 0 && x < edges_[i]) --i;
  while (i + 1 < bins_ && x >= edges_[i + 1]) ++i;
  return i + 1;
}

double QuantileSketch::lower_edge(std::uint32_t b) const {
  if (b == 0) return min_;
  return edges_[std::min(b, bins_ + 1) - 1];
}

double QuantileSketch::upper_edge(std::uint32_t b) const {
  if (b > bins_) return max_;
  return edges_[b];
}

void QuantileSketch::add_to_bin(std::uint32_t bin, double x) {
  assert(bin == bin_of(x));
  ++counts_[bin];
  ++group_counts_[bin / kGroup];
  ++total_;
  min_ = std::min(min_, x);
  max_ = std::max(max_, x);
}

void QuantileSketch::add_bins(std::span<const std::uint32_t> bins, std::span<const double> values) {
  assert(bins.size() == values.size());
  for (std::uint32_t b : bins) {
    ++counts_[b];
    ++group_counts_[b / kGroup];
  }
  total_ += bins.size();
  if (!values.empty()) {
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    min_ = std::min(min_, *lo);
    max_ = std::max(max_, *hi);
  }
}

void QuantileSketch::merge(const QuantileSketch& other) {
  if (!(settings_ == other.settings_)) {
    throw std::invalid_argument("QuantileSketch::merge: different bin settings");
  }
  for (std::size_t b = 0; b < counts_.size(); ++b) counts_[b] += other.counts_[b];
  for (std::size_t g = 0; g < group_counts_.size(); ++g) group_counts_[g] += other.group_counts_[g];
  total_ += other.total_;
  min_ = std::min(min_, other.min_);
  max_ = std::max(max_, other.max_);
}

// The j-th of c values in bin b (1 <= j <= c), spread evenly (in log for inner bins).
double QuantileSketch::interpolate(std::uint32_t b, std::uint64_t j, std::uint64_t c) const {
  const double t = (static_cast<double>(j) - 0.5) / static_cast<double>(c);
  const double lo = std::max(lower_edge(b), min_);
  const double hi = std::min(upper_edge(b), max_);
  if (b == 0 || b > bins_ || lo <= 0.0) return lo + (hi - lo) * t;
  return lo * std::exp(std::log(hi / lo) * t);
}

QuantileSketch::RankValue QuantileSketch::value_at_rank(std::uint64_t k) const {
  if (k < 1 || k > total_) throw std::out_of_range("QuantileSketch::value_at_rank");
  if (k == 1) return {min_, min_, min_};
  if (k == total_) return {max_, max_, max_};
  std::uint64_t before = 0;
  std::size_t g = 0;
  while (before + group_counts_[g] < k) before += group_counts_[g++];
  std::uint32_t b = static_cast<std::uint32_t>(g * kGroup);
  while (before + counts_[b] < k) before += counts_[b++];
  const double lo = std::max(lower_edge(b), min_);
  const double hi = std::min(upper_edge(b), max_);
  const double v = std::clamp(interpolate(b, k - before, counts_[b]), lo, hi);
  return {v, lo, hi};
}

double QuantileSketch::rank_of(double x) const {
  if (total_ == 0 || x < min_) return 0.0;
  if (x >= max_) return static_cast<double>(total_);
  const std::uint32_t b = bin_of(x);
  std::uint64_t before = 0;
  const std::size_t g_end = b / kGroup;
  for (std::size_t g = 0; g < g_end; ++g) before += group_counts_[g];
  for (std::uint32_t i = static_cast<std::uint32_t>(g_end * kGroup); i < b; ++i) {
    before += counts_[i];
  }
  const double lo = std::max(lower_edge(b), min_);
  const double hi = std::min(upper_edge(b), max_);
  double t = 1.0;
  if (hi > lo) {
    t = (b == 0 || b > bins_ || lo <= 0.0) ? (x - lo) / (hi - lo)
                                           : std::log(x / lo) / std::log(hi / lo);
  }
  return static_cast<double>(before) + std::clamp(t, 0.0, 1.0) * static_cast<double>(counts_[b]);
}

std::vector<QuantileSketch::HistogramBin> QuantileSketch::histogram(int per_decade) const {
  if (per_decade < 1) throw std::invalid_argument("histogram: per_decade must be >= 1");
  std::vector<HistogramBin> out;
  if (counts_[0] > 0) out.push_back({min_, edges_[0], counts_[0]});
  long current = -1;
  for (std::uint32_t b = 1; b <= bins_; ++b) {
    // Coarse bin of the inner bin's lower edge (small slack so exact decades stay put).
    const double pos = std::log10(edges_[b - 1] / settings_.lower) * per_decade + 1e-9;
    const long coarse = static_cast<long>(std::floor(pos));
    if (coarse != current) {
      out.push_back({edges_[b - 1], edges_[b], 0});
      current = coarse;
    }
    out.back().upper = edges_[b];
    out.back().count += counts_[b];
  }
  if (counts_[bins_ + 1] > 0) out.push_back({edges_[bins_], max_, counts_[bins_ + 1]});
  return out;
}

bool QuantileSketch::operator==(const QuantileSketch& other) const {
  return settings_ == other.settings_ && total_ == other.total_ && counts_ == other.counts_ &&
         (total_ == 0 || (min_ == other.min_ && max_ == other.max_));
}

void QuantileSketch::serialize(ByteWriter& w) const {
  w.put(settings_.lower);
  w.put(settings_.upper);
  w.put(settings_.relative_width);
  const auto nonzero = static_cast<std::uint64_t>(
      std::count_if(counts_.begin(), counts_.end(), [](std::uint64_t c) { return c != 0; }));
  w.put(nonzero);  // sparse: (bin, count) pairs, bins ascending
  for (std::uint32_t b = 0; b < counts_.size(); ++b) {
    if (counts_[b] == 0) continue;
    w.put(b);
    w.put(counts_[b]);
  }
  w.put(total_);
  w.put(min_);
  w.put(max_);
}

namespace {
constexpr double kMaxDecodedBins = 1e6;
}  // namespace

QuantileSketch QuantileSketch::deserialize(ByteReader& r) {
  SketchSettings s;
  s.lower = r.get<double>();
  s.upper = r.get<double>();
  s.relative_width = r.get<double>();
  // Bounded before the bins are allocated: settings of up to 1e8 bins (1.6 GB) are valid in
  // the constructor, but no servolife run has more than ~2·10^4 (the default settings).
  if (const double k = std::ceil(std::log(s.upper / s.lower) / std::log1p(s.relative_width));
      k > kMaxDecodedBins) {
    throw DecodeError(fmt::format("sketch settings need {:.3g} bins, at most {:.0f} are read", k,
                                  kMaxDecodedBins));
  }
  QuantileSketch q = [&] {
    try {
      return QuantileSketch(s);
    } catch (const std::invalid_argument& e) {
      throw DecodeError(std::string("sketch settings: ") + e.what());
    }
  }();
  const std::uint64_t nonzero = r.get_size(sizeof(std::uint32_t) + sizeof(std::uint64_t));
  std::uint64_t sum = 0;
  std::int64_t last = -1;
  for (std::uint64_t k = 0; k < nonzero; ++k) {
    const auto b = r.get<std::uint32_t>();
    const auto c = r.get<std::uint64_t>();
    if (b >= q.counts_.size() || static_cast<std::int64_t>(b) <= last || c == 0) {
      throw DecodeError("sketch bins out of order or out of range");
    }
    last = b;
    q.counts_[b] = c;
    q.group_counts_[b / kGroup] += c;
    sum += c;
  }
  q.total_ = r.get<std::uint64_t>();
  q.min_ = r.get<double>();
  q.max_ = r.get<double>();
  if (sum != q.total_) throw DecodeError("sketch count differs from its bins");
  if (q.total_ > 0 && !(q.min_ <= q.max_)) throw DecodeError("sketch min > max");
  return q;
}

}  // namespace servolife
