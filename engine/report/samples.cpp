#include "engine/report/samples.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include <fmt/format.h>

#include "engine/report/svg_plot.hpp"

namespace servolife {

namespace {

// One line into `buf` (without the newline): false at the end of the stream or for a line
// longer than kMaxSamplesLine (`too_long` set).
bool next_line(std::istream& in, std::vector<char>& buf, std::string_view& line, bool& too_long) {
  const auto size = static_cast<std::streamsize>(buf.size());
  too_long = false;
  if (!in.getline(buf.data(), size)) {
    too_long = in.gcount() == size - 1;  // failbit with the buffer full, not at the end
    return false;
  }
  auto n = static_cast<std::size_t>(in.gcount());
  if (!in.eof() && n > 0) --n;  // the newline getline consumed (none on a last line)
  line = std::string_view(buf.data(), n);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return true;
}

void split(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

std::optional<double> number(std::string_view cell) {
  double v = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec != std::errc() || end != cell.data() + cell.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

void keep_row(ThinnedRows& t, std::uint64_t row, std::uint64_t cap, double life,
              const std::vector<double>& inputs) {
  if (row % t.stride != 0) return;
  t.life.push_back(life);
  for (std::size_t j = 0; j < inputs.size(); ++j) t.inputs[j].push_back(inputs[j]);
  if (t.life.size() < 2 * cap) return;
  // More rows than summary.json announced: keep every other kept row (stride doubles).
  const auto halve = [](std::vector<double>& v) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < v.size(); i += 2) v[k++] = v[i];
    v.resize(k);
  };
  halve(t.life);
  for (auto& column : t.inputs) halve(column);
  t.stride *= 2;
}

ThinnedRows thinned(std::uint64_t expected_rows, std::uint64_t cap, std::size_t inputs) {
  ThinnedRows t;
  t.stride = std::max<std::uint64_t>(1, (expected_rows + cap - 1) / cap);
  t.inputs.resize(inputs);
  return t;
}

struct Columns {
  std::size_t count = 0, life = 0, censored = 0;
};

// The second pass: equal-width bins (a nice width, about 40 of them) of the positive
// failure lives; empty if the file changed under the reader.
std::optional<SampleHistogram> histogram_pass(std::istream& in, const Columns& col,
                                              const SampleLives& s) {
  if (!(s.max_failure_life > 0)) return std::nullopt;
  in.clear();
  in.seekg(0);
  if (!in) return std::nullopt;
  const double top = s.max_failure_life;
  double width = top / 40 > 0 ? svg::nice_number(top / 40, true) : top;
  const double bins_needed = std::ceil(top / width);
  const int bins = static_cast<int>(std::clamp(bins_needed, 1.0, 1000.0));
  if (bins_needed > 1000) width = top / bins;
  SampleHistogram h;
  h.counts.assign(static_cast<std::size_t>(bins), 0.0);
  for (int i = 0; i <= bins; ++i) h.edges.push_back(i * width);
  std::vector<char> buf(kMaxSamplesLine + 1);
  std::vector<std::string_view> cells;
  std::string_view line;
  bool too_long = false;
  if (!next_line(in, buf, line, too_long)) return std::nullopt;  // the header
  std::uint64_t rows = 0;
  while (next_line(in, buf, line, too_long)) {
    split(line, cells);
    if (cells.size() != col.count) return std::nullopt;
    const auto life = number(cells[col.life]);
    if (!life) return std::nullopt;
    ++rows;
    if (cells[col.censored] == "1" || !(*life > 0)) continue;
    const double bin = std::min(static_cast<double>(bins - 1), std::floor(*life / width));
    h.counts[static_cast<std::size_t>(std::max(bin, 0.0))] += 1;
  }
  if (too_long || rows != s.rows) return std::nullopt;
  return h;
}

}  // namespace

SamplesRead read_samples_csv(std::istream& in, const std::string& name, std::uint64_t expected_rows,
                             bool histogram, std::uint64_t rank_rows, std::uint64_t scatter_rows) {
  rank_rows = std::max<std::uint64_t>(rank_rows, 1);
  scatter_rows = std::max<std::uint64_t>(scatter_rows, 1);
  SamplesRead out;
  std::vector<char> buf(kMaxSamplesLine + 1);
  std::vector<std::string_view> cells;
  std::string_view line;
  bool too_long = false;
  if (!next_line(in, buf, line, too_long)) {
    out.note = too_long ? fmt::format("{} line 1: longer than {} bytes", name, kMaxSamplesLine)
                        : fmt::format("{} is empty", name);
    return out;
  }
  split(line, cells);
  Columns col;
  col.count = cells.size();
  col.life = static_cast<std::size_t>(std::find(cells.begin(), cells.end(), "life_flights") -
                                      cells.begin());
  col.censored =
      static_cast<std::size_t>(std::find(cells.begin(), cells.end(), "censored") - cells.begin());
  if (col.life >= col.count || col.censored >= col.count || col.life == 0) {
    out.note = fmt::format("{} line 1: no life_flights and censored columns after the index", name);
    return out;
  }
  SampleLives s;
  // The sampled inputs: the columns between the index and life_flights.
  for (std::size_t j = 1; j < col.life; ++j) s.input_names.emplace_back(cells[j]);
  if (s.input_names.size() > kMaxInputColumns) {
    out.note = fmt::format("{} line 1: {} input columns, at most {} are read", name,
                           s.input_names.size(), kMaxInputColumns);
    return out;
  }
  s.rank = thinned(expected_rows, rank_rows, s.input_names.size());
  s.scatter = thinned(expected_rows, scatter_rows, s.input_names.size());
  std::vector<double> inputs(s.input_names.size());
  std::uint64_t line_no = 1;
  while (next_line(in, buf, line, too_long)) {
    ++line_no;
    split(line, cells);
    if (cells.size() != col.count) {
      out.note = fmt::format("{} line {}: {} cells, the header has {}", name, line_no, cells.size(),
                             col.count);
      return out;
    }
    const auto life = number(cells[col.life]);
    if (!life) {
      out.note = fmt::format("{} line {}: life_flights is not a finite number", name, line_no);
      return out;
    }
    for (std::size_t j = 0; j < inputs.size(); ++j) {
      const auto v = number(cells[j + 1]);
      if (!v) {
        out.note =
            fmt::format("{} line {}: {} is not a finite number", name, line_no, s.input_names[j]);
        return out;
      }
      inputs[j] = *v;
    }
    if (cells[col.censored] == "1") {
      ++s.censored;
    } else if (!(*life > 0)) {
      ++s.zero_life;
    } else {
      s.max_failure_life = std::max(s.max_failure_life, *life);
    }
    keep_row(s.rank, s.rows, rank_rows, *life, inputs);
    keep_row(s.scatter, s.rows, scatter_rows, *life, inputs);
    ++s.rows;
  }
  if (too_long) {
    out.note = fmt::format("{} line {}: longer than {} bytes", name, line_no + 1, kMaxSamplesLine);
    return out;
  }
  if (histogram) s.histogram = histogram_pass(in, col, s);
  out.lives = std::move(s);
  return out;
}

}  // namespace servolife
