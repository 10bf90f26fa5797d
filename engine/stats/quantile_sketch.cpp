#include "engine/stats/quantile_sketch.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/util/byte_io.hpp"

namespace servolife {

QuantileSketch::QuantileSketch(SketchSettings settings) : settings_(settings) {
  if (!(settings.lower > 0.0 && settings.upper > settings.lower && settings.relative_width > 0.0 &&
        settings.relative_width <= 1.0)) {
    throw std::invalid_argument("QuantileSketch: need 0 < lower < upper, 0 < width <= 1");
  }
  log_g_ = std::log1p(settings.relative_width);
  const double k = std::ceil(std::log(settings.upper / settings.lower) / log_g_);
  if (k > 1e8) throw std::invalid_argument("QuantileSketch: too many bins");
  bins_ = static_cast<std::uint32_t>(std::max(k, 1.0));
  edges_.resize(bins_ + 1);
  for (std::uint32_t i = 0; i <= bins_; ++i) {
    edges_[i] = settings.lower * std::exp(static_cast<double>(i) * log_g_);
  }
  bins_data_.assign(bins_ + 3, Bin{});
  group_counts_.assign((bins_ + 3 + kGroup - 1) / kGroup, 0);
}

std::uint32_t QuantileSketch::bin_of(double x) const {
  assert(!std::isnan(x));
  if (!(x > 0.0)) return 0;
  if (x < edges_.front()) return 1;
  if (x >= edges_.back()) return bins_ + 2;
  // Guess from the logarithm, then settle against the stored edges so that the bin always
  // satisfies edges_[b - 2] <= x < edges_[b - 1] exactly.
  const double guess = std::floor(std::log(x / settings_.lower) / log_g_);
  std::uint32_t i = static_cast<std::uint32_t>(std::clamp(guess, 0.0, double(bins_ - 1)));
  while (i > 0 && x < edges_[i]) --i;
  while (i + 1 < bins_ && x >= edges_[i + 1]) ++i;
  return i + 2;
}

bool QuantileSketch::in_bin(double x, std::uint32_t b) const {
  if (b == 0) return !(x > 0.0);
  if (b == 1) return x > 0.0 && x < edges_.front();
  if (b > bins_ + 1) return x >= edges_.back();
  return x >= edges_[b - 2] && x < edges_[b - 1];
}

double QuantileSketch::min() const {
  for (const Bin& b : bins_data_) {
    if (b.count > 0) return b.lo;
  }
  return std::numeric_limits<double>::infinity();
}

double QuantileSketch::max() const {
  for (auto it = bins_data_.rbegin(); it != bins_data_.rend(); ++it) {
    if (it->count > 0) return it->hi;
  }
  return -std::numeric_limits<double>::infinity();
}

void QuantileSketch::add_to_bin(std::uint32_t bin, double x) {
  assert(bin == bin_of(x));
  Bin& b = bins_data_[bin];
  if (b.count == 0) {
    b.lo = b.hi = x;
  } else {
    b.lo = std::min(b.lo, x);
    b.hi = std::max(b.hi, x);
  }
  ++b.count;
  ++group_counts_[bin / kGroup];
  ++total_;
}

void QuantileSketch::add_bins(std::span<const std::uint32_t> bins, std::span<const double> values) {
  assert(bins.size() == values.size());
  for (std::size_t k = 0; k < bins.size(); ++k) add_to_bin(bins[k], values[k]);
}

void QuantileSketch::merge(const QuantileSketch& other) {
  if (!(settings_ == other.settings_)) {
    throw std::invalid_argument("QuantileSketch::merge: different bin settings");
  }
  for (std::size_t i = 0; i < bins_data_.size(); ++i) {
    const Bin& o = other.bins_data_[i];
    if (o.count == 0) continue;
    Bin& b = bins_data_[i];
    if (b.count == 0) {
      b = o;
      continue;
    }
    b.count += o.count;
    b.lo = std::min(b.lo, o.lo);
    b.hi = std::max(b.hi, o.hi);
  }
  for (std::size_t g = 0; g < group_counts_.size(); ++g) group_counts_[g] += other.group_counts_[g];
  total_ += other.total_;
}

// The j-th of the bin's c values (1 <= j <= c): its min and max exactly, the others spread
// evenly between them (in log where both are positive).
double QuantileSketch::interpolate(const Bin& bin, std::uint64_t j) const {
  if (j <= 1 || bin.lo == bin.hi) return bin.lo;
  if (j >= bin.count) return bin.hi;
  const double t = static_cast<double>(j - 1) / static_cast<double>(bin.count - 1);
  if (!(bin.lo > 0.0)) return bin.lo + (bin.hi - bin.lo) * t;
  return bin.lo * std::exp(std::log(bin.hi / bin.lo) * t);
}

QuantileSketch::RankPlace QuantileSketch::place_of_rank(std::uint64_t k) const {
  if (k < 1 || k > total_) throw std::out_of_range("QuantileSketch: rank out of range");
  std::uint64_t before = 0;
  std::size_t g = 0;
  while (before + group_counts_[g] < k) before += group_counts_[g++];
  auto b = static_cast<std::uint32_t>(g * kGroup);
  while (before + bins_data_[b].count < k) before += bins_data_[b++].count;
  return {b, k - before};
}

QuantileSketch::RankValue QuantileSketch::value_at_rank(std::uint64_t k) const {
  const RankPlace at = place_of_rank(k);
  const Bin& bin = bins_data_[at.bin];
  const double v = interpolate(bin, at.j);
  if (at.j <= 1 || at.j >= bin.count) return {v, v, v};  // the bin's min or max: exact
  return {std::clamp(v, bin.lo, bin.hi), bin.lo, bin.hi};
}

std::uint64_t QuantileSketch::count_before(std::uint32_t b) const {
  std::uint64_t before = 0;
  const std::size_t g_end = b / kGroup;
  for (std::size_t g = 0; g < g_end; ++g) before += group_counts_[g];
  for (auto i = static_cast<std::uint32_t>(g_end * kGroup); i < b; ++i) {
    before += bins_data_[i].count;
  }
  return before;
}

QuantileSketch::RankBracket QuantileSketch::rank_of(double x) const {
  if (total_ == 0) return {0.0, 0, 0};
  const std::uint32_t b = bin_of(x);
  const std::uint64_t before = count_before(b);
  const Bin& bin = bins_data_[b];
  if (bin.count == 0 || x < bin.lo) return {static_cast<double>(before), before, before};
  if (x >= bin.hi) {
    const std::uint64_t through = before + bin.count;
    return {static_cast<double>(through), through, through};
  }
  // lo <= x < hi: at least the min and at most all but the max are <= x.
  const double t = bin.lo > 0.0 ? std::log(x / bin.lo) / std::log(bin.hi / bin.lo)
                                : (x - bin.lo) / (bin.hi - bin.lo);
  const double inside = 1.0 + std::clamp(t, 0.0, 1.0) * static_cast<double>(bin.count - 2);
  return {static_cast<double>(before) + inside, before + 1, before + bin.count - 1};
}

std::vector<QuantileSketch::HistogramBin> QuantileSketch::histogram(int per_decade) const {
  if (per_decade < 1) throw std::invalid_argument("histogram: per_decade must be >= 1");
  std::vector<HistogramBin> out;
  for (std::uint32_t b : {0U, 1U}) {
    const Bin& bin = bins_data_[b];
    if (bin.count > 0) out.push_back({bin.lo, b == 0 ? bin.hi : edges_[0], bin.count});
  }
  long current = -1;
  for (std::uint32_t i = 0; i < bins_; ++i) {
    // Coarse bin of the inner bin's lower edge (small slack so exact decades stay put).
    const double pos = std::log10(edges_[i] / settings_.lower) * per_decade + 1e-9;
    const long coarse = static_cast<long>(std::floor(pos));
    if (coarse != current) {
      out.push_back({edges_[i], edges_[i + 1], 0});
      current = coarse;
    }
    out.back().upper = edges_[i + 1];
    out.back().count += bins_data_[i + 2].count;
  }
  const Bin& top = bins_data_[bins_ + 2];
  if (top.count > 0) out.push_back({edges_[bins_], top.hi, top.count});
  return out;
}

bool QuantileSketch::operator==(const QuantileSketch& other) const {
  if (!(settings_ == other.settings_) || total_ != other.total_) return false;
  for (std::size_t i = 0; i < bins_data_.size(); ++i) {
    const Bin& a = bins_data_[i];
    const Bin& b = other.bins_data_[i];
    if (a.count != b.count || (a.count > 0 && (a.lo != b.lo || a.hi != b.hi))) return false;
  }
  return true;
}

void QuantileSketch::serialize(ByteWriter& w) const {
  w.put(settings_.lower);
  w.put(settings_.upper);
  w.put(settings_.relative_width);
  const auto nonzero = static_cast<std::uint64_t>(std::count_if(
      bins_data_.begin(), bins_data_.end(), [](const Bin& b) { return b.count != 0; }));
  w.put(nonzero);  // sparse: (bin, count, min, max), bins ascending
  for (std::uint32_t b = 0; b < bins_data_.size(); ++b) {
    if (bins_data_[b].count == 0) continue;
    w.put(b);
    w.put(bins_data_[b].count);
    w.put(bins_data_[b].lo);
    w.put(bins_data_[b].hi);
  }
  w.put(total_);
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
  const std::uint64_t nonzero =
      r.get_size(sizeof(std::uint32_t) + sizeof(std::uint64_t) + 2 * sizeof(double));
  std::uint64_t sum = 0;
  std::int64_t last = -1;
  for (std::uint64_t k = 0; k < nonzero; ++k) {
    const auto b = r.get<std::uint32_t>();
    const auto c = r.get<std::uint64_t>();
    const auto lo = r.get<double>();
    const auto hi = r.get<double>();
    if (b >= q.bins_data_.size() || static_cast<std::int64_t>(b) <= last || c == 0) {
      throw DecodeError("sketch bins out of order or out of range");
    }
    if (std::isnan(lo) || std::isnan(hi) || !(lo <= hi) || !q.in_bin(lo, b) || !q.in_bin(hi, b) ||
        (c == 1 && lo != hi)) {
      throw DecodeError("sketch bin extent inconsistent with its bin or count");
    }
    last = b;
    q.bins_data_[b] = {c, lo, hi};
    q.group_counts_[b / kGroup] += c;
    sum += c;
  }
  q.total_ = r.get<std::uint64_t>();
  if (sum != q.total_) throw DecodeError("sketch count differs from its bins");
  return q;
}

}  // namespace servolife
