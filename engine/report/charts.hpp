#pragma once
// The figures of the reliability report, each built from the run directory's data with the
// SVG chart builder. A figure whose data is absent carries a note saying what is missing.
#include <optional>
#include <string>
#include <vector>

#include "engine/report/inputs.hpp"

namespace servolife {

struct ReportFigure {
  std::string id;  // HTML anchor
  std::string title;
  std::string svg;      // empty when the data is missing
  std::string caption;  // what the figure shows, or what is missing
};

// A fitted life distribution of the positive lives (summary.json "life_fits").
struct FittedLife {
  std::string name;  // "Weibull" or "lognormal"
  bool weibull = true;
  double p1 = 0, p2 = 0;  // Weibull: shape beta, scale eta [flights]; lognormal: mu, sigma
  double cdf(double flights) const;
  double pdf(double flights) const;
};

struct LifeFits {
  double zero_fraction = 0;  // p0: lives of 0 (failure at installation)
  std::vector<FittedLife> fits;
  std::string preferred;  // "weibull", "lognormal" or empty
  std::string note;       // what is missing or not fitted
};

LifeFits parse_life_fits(const nlohmann::json& summary);

std::vector<ReportFigure> report_figures(const ReportInputs& in);

}  // namespace servolife
