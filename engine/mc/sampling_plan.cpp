#include "engine/mc/sampling_plan.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/collaborative_call_once.h>
#include <oneapi/tbb/parallel_for.h>
#include <boost/random/uniform_int_distribution.hpp>

#include "engine/mc/random_streams.hpp"

namespace servolife {

namespace {

constexpr double kLowest = 0x1p-53;         // smallest u any plan returns
constexpr double kHighest = 1.0 - 0x1p-53;  // largest u any plan returns

// The plan's shared LHS cache keeps weak references: a block lives while a cursor uses it.
constexpr std::size_t kPruneEvery = 64;

}  // namespace

struct SamplingPlan::LhsCache {
  // One block's strata, computed once by the first cursor that asks; a cursor that asks
  // while it is being computed joins the work (tbb::collaborative_call_once) instead of
  // waiting idle, so the one-block design of a fixed N (L = N) is not a serial start.
  struct Entry {
    tbb::collaborative_once_flag computed;
    LhsBlock block;
  };
  std::mutex mutex;  // guards `live` only
  std::vector<std::weak_ptr<Entry>> live;
};

namespace {

// pi_{b,j} for every dimension j, each from its own stream: the same strata whichever
// thread shuffles which dimension.
void shuffle_strata(SamplingPlan::LhsBlock& b, std::size_t dimensions, std::uint64_t lhs_block) {
  const auto L = static_cast<std::uint32_t>(lhs_block);
  b.strata.resize(dimensions * L);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, dimensions), [&](const auto& range) {
    for (std::size_t j = range.begin(); j != range.end(); ++j) {
      auto first = b.strata.begin() + static_cast<std::ptrdiff_t>(j * L);
      std::iota(first, first + L, std::uint32_t{0});
      SampleRng rng =
          make_rng(b.seed, b.block, Stream::lhs_permutation, static_cast<std::uint32_t>(j));
      // Fisher-Yates (Durstenfeld): swap element m with a uniform one of [0, m].
      for (std::uint32_t m = L - 1; m > 0; --m) {
        boost::random::uniform_int_distribution<std::uint32_t> pick(0, m);
        std::swap(first[m], first[pick(rng)]);
      }
    }
  });
}

}  // namespace

std::string_view to_string(PlanKind kind) {
  switch (kind) {
    case PlanKind::monte_carlo:
      return "monte_carlo";
    case PlanKind::latin_hypercube:
      return "lhs";  // the spelling of monte_carlo.plan and --plan
    case PlanKind::sobol:
      return "sobol";
  }
  return "unknown";
}

std::optional<PlanKind> plan_kind_from(std::string_view name) {
  if (name == "monte_carlo") return PlanKind::monte_carlo;
  if (name == "lhs") return PlanKind::latin_hypercube;
  if (name == "sobol") return PlanKind::sobol;
  return std::nullopt;
}

SamplingPlan::SamplingPlan(PlanKind kind, std::size_t dimensions, std::uint64_t lhs_block)
    : kind_(kind),
      dimensions_(dimensions),
      lhs_block_(lhs_block),
      cache_(std::make_shared<LhsCache>()) {
  if (kind == PlanKind::latin_hypercube && (lhs_block < 1 || lhs_block > kMaxLhsBlock)) {
    throw std::invalid_argument("LHS block size " + std::to_string(lhs_block) +
                                " outside [1, 2^20]");
  }
  if (kind == PlanKind::sobol && dimensions > kMaxSobolDimensions) {
    throw std::invalid_argument("Sobol plan supports at most 3667 dimensions, got " +
                                std::to_string(dimensions));
  }
}

PlanCursor SamplingPlan::cursor() const {
  return PlanCursor(*this);
}

std::vector<double> SamplingPlan::point(std::uint64_t seed, std::uint64_t index) const {
  std::vector<double> u(dimensions_);
  PlanCursor c(*this);
  c.fill(seed, index, u);
  return u;
}

std::shared_ptr<const SamplingPlan::LhsBlock> SamplingPlan::lhs_strata(std::uint64_t seed,
                                                                       std::uint64_t block) const {
  std::shared_ptr<LhsCache::Entry> entry;
  {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    auto& live = cache_->live;
    for (const auto& w : live) {
      if (auto p = w.lock(); p && p->block.seed == seed && p->block.block == block) {
        entry = std::move(p);
        break;
      }
    }
    if (!entry) {
      entry = std::make_shared<LhsCache::Entry>();
      entry->block.seed = seed;  // set before the entry is published; read-only after
      entry->block.block = block;
      if (live.size() >= kPruneEvery) {
        std::erase_if(live, [](const auto& w) { return w.expired(); });
      }
      live.push_back(entry);
    }
  }
  tbb::collaborative_call_once(entry->computed,
                               [&] { shuffle_strata(entry->block, dimensions_, lhs_block_); });
  return {entry, &entry->block};  // aliasing: the block lives while a cursor holds it
}

PlanCursor::PlanCursor(const SamplingPlan& plan) : plan_(&plan) {
  if (plan.kind() == PlanKind::sobol && plan.dimensions() > 0) {
    sobol_.emplace(plan.dimensions());
    next_ = 1;  // a fresh boost engine yields point 1 (it skips the origin)
    shift_.resize(plan.dimensions());
  }
}

void PlanCursor::fill(std::uint64_t seed, std::uint64_t first, std::span<double> u) {
  if (plan_->dimensions() == 0) return;
  if (u.size() % plan_->dimensions() != 0) {
    throw std::invalid_argument("PlanCursor::fill: buffer is not a multiple of the dimension");
  }
  switch (plan_->kind()) {
    case PlanKind::monte_carlo:
      fill_monte_carlo(seed, first, u);
      return;
    case PlanKind::latin_hypercube:
      fill_latin_hypercube(seed, first, u);
      return;
    case PlanKind::sobol:
      fill_sobol(seed, first, u);
      return;
  }
}

void PlanCursor::fill_monte_carlo(std::uint64_t seed, std::uint64_t first,
                                  std::span<double> u) const {
  const std::size_t D = plan_->dimensions();
  const std::size_t n = u.size() / D;
  for (std::size_t r = 0; r < n; ++r) {
    SampleRng rng = make_rng(seed, first + r, Stream::parameters);
    for (std::size_t j = 0; j < D; ++j) u[r * D + j] = uniform_open(rng);
  }
}

void PlanCursor::fill_latin_hypercube(std::uint64_t seed, std::uint64_t first,
                                      std::span<double> u) {
  const std::size_t D = plan_->dimensions();
  const std::size_t n = u.size() / D;
  const std::uint64_t L = plan_->lhs_block();
  const double inv_L = 1.0 / static_cast<double>(L);
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint64_t i = first + r;
    const std::uint64_t block = i / L;
    const std::uint64_t k = i % L;
    if (!block_ || block_->seed != seed || block_->block != block) {
      block_.reset();  // release before asking, so the cache can drop an unused block
      block_ = plan_->lhs_strata(seed, block);
    }
    SampleRng rng = make_rng(seed, i, Stream::parameters);
    for (std::size_t j = 0; j < D; ++j) {
      const double v = uniform_open(rng);  // jitter inside the stratum
      const double stratum = static_cast<double>(block_->strata[j * L + k]);
      u[r * D + j] = std::clamp((stratum + v) * inv_L, kLowest, kHighest);
    }
  }
}

void PlanCursor::fill_sobol(std::uint64_t seed, std::uint64_t first, std::span<double> u) {
  const std::size_t D = plan_->dimensions();
  const std::size_t n = u.size() / D;
  if (shift_seed_ != seed) {
    for (std::size_t j = 0; j < D; ++j) {
      shift_[j] = stream_key(seed, j, Stream::sobol_shift);
    }
    shift_seed_ = seed;
  }
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint64_t i = first + r;
    double* row = u.data() + r * D;
    if (i == 0) {  // the origin, which boost's engine never yields
      for (std::size_t j = 0; j < D; ++j) row[j] = word_to_open01(shift_[j]);
      continue;
    }
    if (next_ != i) {
      // boost's sequence number s holds Sobol point s + 1 (Gray code of s + 1).
      sobol_->seed(i - 1);
      next_ = i;
    }
    for (std::size_t j = 0; j < D; ++j) row[j] = word_to_open01((*sobol_)() ^ shift_[j]);
    ++next_;
  }
}

}  // namespace servolife
