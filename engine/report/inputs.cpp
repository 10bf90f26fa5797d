#include "engine/report/inputs.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>

#include <fmt/format.h>

#include "engine/util/input_error.hpp"
#include "engine/util/output.hpp"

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
  // mean_lower/mean_upper (and sd, se) are null below two samples: optional.
  for (const char* p : {"/samples", "/life/mean"}) {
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
  in.summary = parse_summary(read_text_file(summary_file,
                                            "summary.json (run servolife run "
                                            "CONFIG --out DIR first)"),
                             summary_file);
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
  const auto samples_file = dir / "samples.csv";
  if (!std::filesystem::exists(samples_file, ec)) {
    in.samples_note = "DIR/samples.csv is absent (run with --samples-csv)";
  } else if (std::ifstream csv(samples_file, std::ios::binary); !csv) {
    in.samples_note = fmt::format("{} cannot be opened", samples_file.string());
  } else {
    const double n = json_number(in.summary, "/samples").value_or(0.0);
    SamplesRead r = read_samples_csv(csv, samples_file.string(),
                                     n > 0 && n < 1e18 ? static_cast<std::uint64_t>(n) : 0,
                                     summary_histogram(in.summary) == nullptr);
    in.samples = std::move(r.lives);
    in.samples_note = std::move(r.note);
  }
  return in;
}

nlohmann::json parse_report_json(const std::string& text, const std::filesystem::path& file) {
  try {
    // Nesting is bounded: serialising a value (json_text) recurses once per level.
    return nlohmann::json::parse(text, [&](int depth, nlohmann::json::parse_event_t,
                                           nlohmann::json&) {
      if (depth > kMaxReportJsonDepth) {
        throw InputError(fmt::format("{}: nested deeper than {} levels (no servolife document is)",
                                     file.string(), kMaxReportJsonDepth));
      }
      return true;
    });
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond the doubles ("1e400").
    throw InputError(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
}

nlohmann::json parse_summary(const std::string& text, const std::filesystem::path& file) {
  nlohmann::json j = parse_report_json(text, file);
  check_summary(j, file);
  return j;
}

const nlohmann::json* summary_histogram(const nlohmann::json& s) {
  const auto* h = json_object(s, "/life_histogram");
  if (!h) return nullptr;
  const auto* edges = json_array(*h, "/edges");
  const auto* counts = json_array(*h, "/counts");
  return edges && counts && counts->size() + 1 == edges->size() && !counts->empty() ? h : nullptr;
}

}  // namespace servolife
