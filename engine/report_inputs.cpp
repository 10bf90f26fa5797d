#include "engine/report_inputs.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <sstream>

#include <fmt/format.h>

#include "engine/input_error.hpp"
#include "engine/output.hpp"

namespace servolife {

namespace {

std::string utc_text(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

// Every report needs these; the rest of summary.json is optional and each missing part is
// named in the report where it would appear.
void check_summary(const nlohmann::json& s, const std::filesystem::path& file) {
  if (!s.is_object()) throw InputError(fmt::format("{}: not a JSON object", file.string()));
  for (const char* p : {"/samples", "/life/mean", "/life/mean_lower", "/life/mean_upper"}) {
    if (!json_number(s, p)) {
      throw InputError(
          fmt::format("{}: missing or non-numeric field {} (is this a servolife "
                      "summary.json?)",
                      file.string(), p));
    }
  }
  for (const char* p : {"/life/b1", "/life/b10", "/life/b50", "/failure_modes"}) {
    if (!json_object(s, p)) {
      throw InputError(fmt::format("{}: missing object {}", file.string(), p));
    }
  }
  const nlohmann::json* rel = json_object(s, "/reliability");
  if (!rel) throw InputError(fmt::format("{}: missing object /reliability", file.string()));
  std::size_t n = 0;
  for (const char* key : {"flights", "R", "lower", "upper"}) {
    const auto* a = json_array(*rel, std::string("/") + key);
    if (!a)
      throw InputError(fmt::format("{}: /reliability/{} is not an array", file.string(), key));
    if (key[0] != 'f' && a->size() != n) {
      throw InputError(fmt::format("{}: /reliability/{} has {} entries, /reliability/flights {}",
                                   file.string(), key, a->size(), n));
    }
    n = a->size();
    for (const auto& v : *a) {
      if (!v.is_number() || !std::isfinite(v.get<double>())) {
        throw InputError(fmt::format("{}: /reliability/{} holds a non-number", file.string(), key));
      }
    }
  }
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ls(line);
  for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
  return cells;
}

std::optional<double> parse_number(const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Lives, censoring and the sampled inputs (the columns between index and life_flights) of
// samples.csv; empty on any irregularity, since the file is optional extra data.
std::optional<SampleLives> read_samples_csv(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  std::istringstream in(read_text_file(file, "samples.csv"));
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  const std::vector<std::string> header = split_csv(line);
  const auto life_col = std::find(header.begin(), header.end(), "life_flights") - header.begin();
  const auto censored_col = std::find(header.begin(), header.end(), "censored") - header.begin();
  if (life_col >= std::ssize(header) || censored_col >= std::ssize(header)) return std::nullopt;
  SampleLives lives;
  for (std::ptrdiff_t j = 1; j < life_col; ++j) lives.inputs.push_back({header[j], {}});
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split_csv(line);
    if (cells.size() != header.size()) return std::nullopt;
    const auto life = parse_number(cells[life_col]);
    if (!life) return std::nullopt;
    lives.life.push_back(*life);
    lives.censored.push_back(cells[censored_col] == "1");
    for (std::ptrdiff_t j = 1; j < life_col; ++j) {
      const auto v = parse_number(cells[j]);
      if (!v) return std::nullopt;
      lives.inputs[j - 1].second.push_back(*v);
    }
  }
  return lives;
}

}  // namespace

std::optional<double> json_number(const nlohmann::json& j, const std::string& pointer) {
  const nlohmann::json::json_pointer p(pointer);
  if (!j.contains(p)) return std::nullopt;
  const auto& v = j.at(p);
  if (!v.is_number()) return std::nullopt;
  const double x = v.get<double>();
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}

const nlohmann::json* json_object(const nlohmann::json& j, const std::string& pointer) {
  const nlohmann::json::json_pointer p(pointer);
  return j.contains(p) && j.at(p).is_object() ? &j.at(p) : nullptr;
}

const nlohmann::json* json_array(const nlohmann::json& j, const std::string& pointer) {
  const nlohmann::json::json_pointer p(pointer);
  return j.contains(p) && j.at(p).is_array() ? &j.at(p) : nullptr;
}

bool json_bool(const nlohmann::json& j, const std::string& pointer, bool otherwise) {
  const nlohmann::json::json_pointer p(pointer);
  return j.contains(p) && j.at(p).is_boolean() ? j.at(p).get<bool>() : otherwise;
}

std::string json_text(const nlohmann::json& j, const std::string& pointer,
                      const std::string& otherwise) {
  const nlohmann::json::json_pointer p(pointer);
  if (!j.contains(p)) return otherwise;
  const auto& v = j.at(p);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return otherwise;
  return v.dump();
}

std::optional<ZeroLife> zero_life(const nlohmann::json& s) {
  if (const auto p0 = json_number(s, "/life_fits/zero_life/fraction")) {
    return ZeroLife{*p0, json_number(s, "/life_fits/zero_life/lower"),
                    json_number(s, "/life_fits/zero_life/upper"),
                    json_number(s, "/life_fits/zero_life/count")};
  }
  if (json_number(s, "/reliability/flights/0") != 0.0) return std::nullopt;
  const auto r0 = json_number(s, "/reliability/R/0");
  const auto lo = json_number(s, "/reliability/lower/0"),
             hi = json_number(s, "/reliability/upper/0");
  const auto n = json_number(s, "/samples");
  if (!r0 || !lo || !hi || !n) return std::nullopt;
  // R(0) = P(life > 0): its complement is the zero-life share, the bounds swap.
  return ZeroLife{1 - *r0, 1 - *hi, 1 - *lo, std::round((1 - *r0) * *n)};
}

std::string format_flights(const std::optional<double>& v) {
  return v ? fmt::format("{:.0f}", *v) : "—";
}

std::string format_percent(const std::optional<double>& share, int decimals) {
  return share ? fmt::format("{:.{}f} %", 100.0 * *share, decimals) : "—";
}

std::string format_general(const std::optional<double>& v, int significant) {
  return v ? fmt::format("{:.{}g}", *v, significant) : "—";
}

std::string report_date(const std::optional<std::string>& date) {
  if (date) return *date;
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"); epoch && *epoch) {
    char* end = nullptr;
    errno = 0;
    const long long t = std::strtoll(epoch, &end, 10);
    if (*end != '\0' || errno != 0 || t < 0) {
      throw InputError(
          fmt::format("SOURCE_DATE_EPOCH={}: not a number of seconds since 1970-01-01 UTC", epoch));
    }
    return utc_text(static_cast<std::time_t>(t));
  }
  return utc_text(std::time(nullptr));
}

ReportInputs load_report_inputs(const std::filesystem::path& dir, std::string generated) {
  ReportInputs in;
  in.dir = dir;
  in.generated = std::move(generated);
  const auto summary_file = dir / "summary.json";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(
        fmt::format("{}: not a directory (expected the --out DIR of servolife run)", dir.string()));
  }
  in.studies = load_study_inputs(dir);
  if (!in.studies.empty() && !std::filesystem::exists(summary_file, ec)) {
    // A study-only report is not supported: the report's header, summary and run metadata
    // come from the run's summary.json.
    throw InputError(
        fmt::format("{}: missing; {} holds sensitivity studies but a report needs the run too: run "
                    "servolife run CONFIG --out {} (same config) and then servolife report {}",
                    summary_file.string(), dir.string(), dir.string(), dir.string()));
  }
  const std::string text = read_text_file(summary_file,
                                          "summary.json (run servolife run "
                                          "CONFIG --out DIR first)");
  try {
    in.summary = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(fmt::format("{}: not valid JSON: {}", summary_file.string(), e.what()));
  }
  check_summary(in.summary, summary_file);
  struct stat st {};
  in.run_date = json_text(in.summary, "/timing/finished_utc", "");  // runs since 0.1.0's
  if (in.run_date.empty() && ::stat(summary_file.c_str(), &st) == 0) {
    in.run_date = utc_text(st.st_mtime) + " (summary.json written)";
  }
  const auto config_file = dir / "config.toml";
  if (!std::filesystem::exists(config_file, ec)) {
    in.config_note = fmt::format(
        "{} is absent (written by servolife run --out since it copies "
        "the config)",
        config_file.string());
  } else {
    try {
      in.config = load_config(config_file);
    } catch (const InputError& e) {
      in.config_note = fmt::format("{} could not be loaded: {}", config_file.string(), e.what());
    }
  }
  in.samples = read_samples_csv(dir / "samples.csv");
  return in;
}

}  // namespace servolife
