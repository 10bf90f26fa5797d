#pragma once
// DIR/samples.csv for the report, read as a stream in bounded memory whatever its row count:
// counts and the largest failure life over every row, every k-th row kept for the rank
// correlations and the scatter plot (k from the row count summary.json announces, doubled
// if the file holds more), and the life histogram in a second pass when it is needed.
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace servolife {

// Every `stride`-th row (rows 0, stride, 2·stride, …) of samples.csv: the life and each
// sampled input (same order as SampleLives::input_names).
struct ThinnedRows {
  std::uint64_t stride = 1;
  std::vector<double> life;
  std::vector<std::vector<double>> inputs;
};

struct SampleHistogram {
  std::vector<double> edges, counts;  // positive failure lives, equal-width bins
};

struct SampleLives {
  std::uint64_t rows = 0, censored = 0, zero_life = 0;
  double max_failure_life = 0;           // largest positive failure life [flights]
  std::vector<std::string> input_names;  // config keys of the input columns
  ThinnedRows rank;                      // for Spearman's rho: at most ~kRankRows rows
  ThinnedRows scatter;                   // for the life-vs-input plot: at most ~kScatterRows
  std::optional<SampleHistogram> histogram;
};

inline constexpr std::uint64_t kRankRows = 20000;
inline constexpr std::uint64_t kScatterRows = 2000;
// Beyond these a samples.csv is not used (said in the report): no run writes them.
inline constexpr std::size_t kMaxSamplesLine = 1 << 20;  // bytes
inline constexpr std::size_t kMaxInputColumns = 1000;

// The reader's result: the lives, or why the file is not used (`note`, naming the line).
struct SamplesRead {
  std::optional<SampleLives> lives;
  std::string note;
};

// Reads samples.csv from `in` (named `name` in notes). `expected_rows` (summary.json's
// sample count) sets the thinning strides (at most ~rank_rows and ~scatter_rows kept);
// `histogram` asks for the second pass (the stream must be seekable). Never throws for bad
// content: an irregular file gives a note.
SamplesRead read_samples_csv(std::istream& in, const std::string& name, std::uint64_t expected_rows,
                             bool histogram, std::uint64_t rank_rows = kRankRows,
                             std::uint64_t scatter_rows = kScatterRows);

}  // namespace servolife
