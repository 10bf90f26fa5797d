#pragma once
// Shared by the report fuzz targets: the report built in memory from ReportInputs (both
// documents, as `servolife report` writes them) and a small valid summary.json for the
// targets that fuzz another input. Any exception other than InputError is a bug (abort).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "engine/report/charts.hpp"
#include "engine/report/html.hpp"
#include "engine/report/inputs.hpp"
#include "engine/report/markdown.hpp"
#include "engine/report/studies.hpp"
#include "engine/util/input_error.hpp"

namespace servolife::fuzz {

// A summary.json of 3 samples (two failures, one censored) without life_histogram, so the
// samples.csv target also runs the histogram pass.
inline const char* const kSummary = R"({
  "servolife_version": "fuzz", "config": "fuzz.toml", "seed": 1, "plan": "mc",
  "samples": 3, "requested_samples": 3, "horizon_flights": 1000, "confidence": 0.9,
  "life": {"mean": 500, "mean_lower": 100, "mean_upper": 900, "sd": 300,
           "b1": {"value": 10, "lower": null, "upper": 20, "censored": false},
           "b10": {"value": 100, "lower": 10, "upper": 200, "censored": false},
           "b50": {"value": null, "lower": 400, "upper": null, "censored": true}},
  "reliability": {"flights": [0, 500, 1000], "R": [1, 0.66, 0.33],
                  "lower": [0.9, 0.3, 0.1], "upper": [1, 0.9, 0.6]},
  "failure_modes": {"erosion": {"count": 1, "share": 0.33, "lower": 0.01, "upper": 0.8},
                    "clamping": {"count": 1, "share": 0.33, "lower": 0.01, "upper": 0.8},
                    "censored": {"count": 1, "share": 0.33}},
  "failures_by_class": {"7": {"erosion": 1, "clamping": 1}},
  "inputs": [{"path": "valve.x", "unit": "m", "distribution": "normal"}]
})";

// Both documents of the report of `in` (the work of write_report without the files).
inline void render(const ReportInputs& in) {
  const std::vector<ReportFigure> figures = report_figures(in);
  const std::vector<StudySection> studies = study_sections(in.studies);
  (void)report_html(in, figures, studies);
  (void)report_markdown(in, figures, studies);
}

inline ReportInputs inputs_with_summary(const std::string& summary_text) {
  ReportInputs in;
  in.dir = "fuzz";
  in.generated = "2026-01-01 00:00 UTC";
  in.config_note = "fuzz: no config";
  in.samples_note = "fuzz: no samples.csv";
  in.summary = parse_summary(summary_text, "fuzz/summary.json");
  return in;
}

// Runs `body`; an InputError is a proper rejection, anything else aborts with its message.
template <class F>
int guarded(const char* target, F&& body) {
  try {
    body();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: not an InputError: %s\n", target, e.what());
    std::abort();
  }
  return 0;
}

}  // namespace servolife::fuzz
