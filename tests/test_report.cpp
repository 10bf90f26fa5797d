// `servolife report DIR` and `run --report`: a real run through the binary, then the
// structure of report.html (well-formed SVG with data in every plot, nothing external),
// report.md's numbers against summary.json, determinism, input errors, and a fixture with the
// life_fits / kaplan_meier / life_histogram fields (fitted density scaled to counts).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <boost/math/distributions/weibull.hpp>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "regex_support.hpp"
#include "test_report_xml.hpp"

using namespace servolife::test;
namespace fs = std::filesystem;

namespace {

const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";

// One small real run shared by the test cases (uq-baseline: zero lives, both modes).
const fs::path& run_dir() {
  static const fs::path dir = [] {
    const fs::path d = temp_path("report_run");
    fs::remove_all(d);
    const Result r = run("run " + kUq + " --samples 2000 --threads 2 --samples-csv --out " +
                         d.string() + " --report");
    REQUIRE(r.exit_code == 0);
    return d;
  }();
  return dir;
}

// Exit code of a shell command line (for environment variables before the binary).
int run_shell(const std::string& cmd) {
  const int status = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json summary_of(const fs::path& dir) {
  return nlohmann::json::parse(read_file(dir / "summary.json"));
}

// Checks one SVG: well-formed, every coordinate a finite number, and some plotted data.
void check_svg(const std::string& svg) {
  std::unique_ptr<XmlElement> root;
  REQUIRE_NOTHROW(root = parse_xml(svg));
  REQUIRE(root->name == "svg");
  int data = 0;
  for (const char* tag : {"rect", "line", "circle", "path", "text"}) {
    for (const XmlElement* e : root->all(tag)) {
      for (const char* a : {"x", "y", "width", "height", "cx", "cy", "r", "x1", "y1", "x2", "y2"}) {
        if (e->attributes.count(a)) {
          INFO(tag << " " << a << "=" << e->attributes.at(a));
          CHECK(finite_number(e->attributes.at(a)));
        }
      }
    }
  }
  const std::string point = R"([ML](-?[0-9.]+) (-?[0-9.]+))";
  const XmlElement* plotted = nullptr;
  REQUIRE_NOTHROW(plotted = &data_group(*root));
  for (const XmlElement* p : plotted->all("path")) {
    const std::string& d = p->attributes.at("d");
    CHECK(d.find("nan") == std::string::npos);
    CHECK(d.find("inf") == std::string::npos);
    if (regex_find_all(d, point).size() >= 2) ++data;
  }
  for (const XmlElement* r : plotted->all("rect")) {
    data += std::stod(r->attributes.at("height")) > 0 && std::stod(r->attributes.at("width")) > 0;
  }
  data += static_cast<int>(plotted->all("circle").size());
  CHECK(data > 0);
}

// The cells of the Markdown table row starting with `label`.
std::vector<std::string> md_row(const std::string& md, const std::string& label) {
  const auto pos = md.find("| " + label + " |");
  REQUIRE(pos != std::string::npos);
  const std::string line = md.substr(pos, md.find('\n', pos) - pos);
  std::vector<std::string> cells;
  std::size_t start = 1;
  for (std::size_t bar = line.find(" |", start); bar != std::string::npos;
       bar = line.find(" |", start)) {
    cells.push_back(line.substr(start + 1, bar - start - 1));
    start = bar + 2;
  }
  return cells;
}

// "[a, b]" -> {a, b}
std::pair<double, double> interval_of(const std::string& cell) {
  const auto m = regex_match_groups(cell, R"(\[(-?[0-9.]+), (-?[0-9.]+)\])");
  REQUIRE(m);
  return {std::stod((*m)[1]), std::stod((*m)[2])};
}

}  // namespace

TEST_CASE("run --report writes a self-contained report.html with data in every plot", "[report]") {
  const std::string html = read_file(run_dir() / "report.html");
  REQUIRE(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(html.find("</html>") != std::string::npos);
  // Nothing fetched, nothing run: no scripts, links, imports, URLs or external sources.
  for (const char* banned : {"<script", "http:", "https:", "<link", "@import", "src=", "<img"}) {
    INFO(banned);
    CHECK(html.find(banned) == std::string::npos);
  }
  for (std::size_t p = html.find("url("); p != std::string::npos; p = html.find("url(", p + 1)) {
    CHECK(html.compare(p, 5, "url(#") == 0);  // only references to the document's own clip paths
  }
  for (const char* id :
       {"summary", "figures", "fits", "inputs", "run", "reliability", "histogram", "weibull-plot",
        "modes-by-class", "convergence", "input-influence", "life-vs-input", "step"}) {
    INFO(id);
    CHECK(html.find(std::string("id=\"") + id + "\"") != std::string::npos);
  }
  const auto svgs = svg_fragments(html);
  // reliability, histogram, Weibull plot, mode shares, modes by class, convergence, input
  // rank correlations, life vs the top input, step, three degradation curves.
  CHECK(svgs.size() == 12);
  for (const auto& svg : svgs) check_svg(svg);
  // Clip-path ids are unique within the document.
  std::set<std::string> ids;
  for (const auto& m : regex_find_all(html, "clipPath id=\"([^\"]+)\"")) {
    CHECK(ids.insert(m[1]).second);
  }
  // Every axis carries a unit: each chart's axis labels have a bracketed unit.
  for (const auto& svg : svgs) {
    const auto root = parse_xml(svg);
    int labelled = 0;
    for (const XmlElement* t : root->all("text")) labelled += regex_contains(t->text, R"(\[.+\])");
    CHECK(labelled >= 1);
  }
  // The metadata the issue asks for.
  const nlohmann::json s = summary_of(run_dir());
  CHECK(html.find(s["config_sha256"].get<std::string>()) != std::string::npos);
  CHECK(html.find(std::to_string(s["seed"].get<std::uint64_t>())) != std::string::npos);
}

TEST_CASE("report.md carries summary.json's numbers", "[report]") {
  const std::string md = read_file(run_dir() / "report.md");
  const nlohmann::json s = summary_of(run_dir());
  const nlohmann::json& life = s["life"];
  // Lives are printed to the whole flight: equal to summary.json's within the rounding (0.5).
  const auto mean = md_row(md, "mean life [flights]");
  CHECK(std::stod(mean[1]) == Approx(life["mean"].get<double>()).margin(0.5));
  const auto [lo, hi] = interval_of(mean[2]);
  CHECK(lo == Approx(life["mean_lower"].get<double>()).margin(0.5));
  CHECK(hi == Approx(life["mean_upper"].get<double>()).margin(0.5));
  for (const std::string b : {"b1", "b10", "b50"}) {
    std::string label = b;
    label[0] = 'B';
    const auto row = md_row(md, label + " life [flights]");
    REQUIRE(life[b]["value"].is_number());  // uq-baseline fails well inside the horizon
    CHECK(std::stod(row[1]) == Approx(life[b]["value"].get<double>()).margin(0.5));
    const auto [blo, bhi] = interval_of(row[2]);
    CHECK(blo == Approx(life[b]["lower"].get<double>()).margin(0.5));
    CHECK(bhi == Approx(life[b]["upper"].get<double>()).margin(0.5));
  }
  // Shares to 0.1 %.
  for (const std::string mode : {"erosion", "clamping"}) {
    const auto row = md_row(md, mode + " failures");
    CHECK(std::stod(row[1]) ==
          Approx(100 * s["failure_modes"][mode]["share"].get<double>()).margin(0.05));
  }
  CHECK(std::stod(md_row(md, "censored fraction")[1]) ==
        Approx(100 * s["censored_fraction"].get<double>()).margin(0.05));
  CHECK(md_row(md, "samples N")[1] == std::to_string(s["samples"].get<std::uint64_t>()));
  CHECK(md_row(md, "run date")[1] == s["timing"]["finished_utc"].get<std::string>());
  // The fitted Weibull shape, printed to 4 significant digits (the life_fits block of the run).
  REQUIRE(s["life_fits"]["weibull"]["fitted"].get<bool>());
  const std::string shape =
      fmt::format("| {:.4g} |", s["life_fits"]["weibull"]["shape"].get<double>());
  CHECK(md.find("shape β [–] " + shape) != std::string::npos);
}

TEST_CASE("report output is deterministic apart from the date", "[report]") {
  const fs::path d = run_dir();
  REQUIRE(run("report " + d.string() + " --date 2026-12-14 --quiet").exit_code == 0);
  const std::string first = read_file(d / "report.html"), first_md = read_file(d / "report.md");
  REQUIRE(run("report " + d.string() + " --date 2026-12-14").exit_code == 0);
  CHECK(read_file(d / "report.html") == first);
  CHECK(read_file(d / "report.md") == first_md);
  CHECK(first.find("report generated 2026-12-14") != std::string::npos);
  // SOURCE_DATE_EPOCH (reproducible-builds convention): 86400 s = 1970-01-02 00:00 UTC.
  const auto epoch = run_shell("SOURCE_DATE_EPOCH=86400 " + kBinary + " report " + d.string());
  REQUIRE(epoch == 0);
  CHECK(read_file(d / "report.md").find("1970-01-02 00:00 UTC") != std::string::npos);
  const auto bad = run_shell("SOURCE_DATE_EPOCH=yesterday " + kBinary + " report " + d.string());
  CHECK(bad == 2);
}

TEST_CASE("run --report --json keeps stdout one JSON document", "[report]") {
  const fs::path d = temp_path("report_json");
  fs::remove_all(d);
  const Result r = run("run " + kUq + " --samples 200 --out " + d.string() + " --report --json");
  REQUIRE(r.exit_code == 0);
  nlohmann::json j;
  REQUIRE_NOTHROW(j = nlohmann::json::parse(r.out));
  CHECK(j["samples"] == 200);
  CHECK(fs::exists(d / "report.html"));
  CHECK(fs::exists(d / "report.md"));
  fs::remove_all(d);
}

TEST_CASE("a bad run directory is an input error naming the file", "[report]") {
  const fs::path d = temp_path("report_bad");
  fs::remove_all(d);
  Result r = run("report " + d.string());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("not a directory") != std::string::npos);
  fs::create_directories(d);
  r = run("report " + d.string());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("summary.json") != std::string::npos);
  std::ofstream(d / "summary.json") << "{\"samples\": 10, \"life\": ";
  r = run("report " + d.string());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("summary.json: not valid JSON") != std::string::npos);
  std::ofstream(d / "summary.json") << "{\"samples\": 10, \"life\": {\"mean\": \"long\"}}";
  r = run("report " + d.string());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("/life/mean") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "report.html"));
  CHECK_FALSE(fs::exists(d / "report.md"));
  r = run("run " + kUq + " --samples 10 --report");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--report needs --out DIR") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("life_fits, kaplan_meier and life_histogram are rendered when present", "[report]") {
  // A fixture: the real summary plus the fields of the life-fitting work, with a histogram
  // whose counts are exactly the fitted Weibull mixture's expected counts per bin.
  const fs::path d = temp_path("report_fits");
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(run_dir() / "config.toml", d / "config.toml");
  nlohmann::json s = summary_of(run_dir());
  const double n = s["samples"].get<double>(), p0 = 0.1, beta = 1.6, eta = 15000;
  const boost::math::weibull_distribution<> w(beta, eta);
  nlohmann::json blives = nlohmann::json::array();
  for (double p : {0.01, 0.1, 0.5}) {
    const double v = p <= p0 ? 0.0 : quantile(w, (p - p0) / (1 - p0));
    blives.push_back({{"p", p},
                      {"value", v},
                      {"fisher_lower", 0.9 * v},
                      {"fisher_upper", 1.1 * v},
                      {"lr_lower", 0.91 * v},
                      {"lr_upper", 1.12 * v}});
  }
  s["life_fits"] = {
      {"fitted_on", "positive lives, right-censored at the horizon"},
      {"zero_life", {{"count", p0 * n}, {"fraction", p0}, {"lower", 0.09}, {"upper", 0.11}}},
      {"weibull",
       {{"fitted", true},
        {"shape", beta},
        {"scale", eta},
        {"shape_lower", 1.5},
        {"shape_upper", 1.7},
        {"scale_lower", 14500},
        {"scale_upper", 15500},
        {"log_likelihood", -1234.5},
        {"aic", 2473.0},
        {"b_lives", blives},
        {"anderson_darling", 0.42},
        {"ks", {{"statistic", 0.021}, {"p_value", 0.37}}}}},
      {"lognormal", {{"fitted", false}, {"reason", "fixture: no lognormal fit"}}},
      {"preferred", "weibull"}};
  nlohmann::json km = nlohmann::json::array();
  const auto& rel = s["reliability"];
  for (std::size_t i = 0; i < rel["flights"].size(); ++i) {
    km.push_back({{"flights", rel["flights"][i]},
                  {"reliability", rel["R"][i]},
                  {"lower", rel["lower"][i]},
                  {"upper", rel["upper"][i]},
                  {"at_risk", 100}});
  }
  s["kaplan_meier"] = km;
  std::vector<double> edges, counts;
  for (int i = 0; i <= 40; ++i) edges.push_back(1000.0 * i);
  for (int i = 0; i < 40; ++i) {
    counts.push_back(n * (1 - p0) * (cdf(w, edges[i + 1]) - cdf(w, edges[i])));
  }
  s["life_histogram"] = {{"unit", "flights"},
                         {"edges", edges},
                         {"counts", counts},
                         {"zero_life", p0 * n},
                         {"censored", 0}};
  std::ofstream(d / "summary.json") << s.dump(2);
  const Result r = run("report " + d.string() + " --date fixture");
  REQUIRE(r.exit_code == 0);
  const std::string html = read_file(d / "report.html"), md = read_file(d / "report.md");
  for (const auto& svg : svg_fragments(html)) check_svg(svg);
  CHECK(html.find("Kaplan–Meier") != std::string::npos);
  CHECK(md.find("| Weibull (preferred) | shape β [–] | 1.6 | [1.5, 1.7] |") != std::string::npos);
  CHECK(md.find("fixture: no lognormal fit") != std::string::npos);
  // B10 of the mixture: (0.1 - p0) = 0 -> the 0 quantile; B50 with Fisher/LR bounds.
  const double b50 = quantile(w, (0.5 - p0) / (1 - p0));
  CHECK(md.find(fmt::format("| Weibull (preferred) | 50.0 % | {:.0f} | [{:.0f}, {:.0f}] |", b50,
                            0.9 * b50, 1.1 * b50)) != std::string::npos);
  CHECK(md.find("| zero-life fraction p₀ | 10.00 % | [9.0 %, 11.0 %] |") != std::string::npos);

  // The Weibull density curve, N (1 - p0) f(x) Δ, meets the bar tops (the exact expected counts)
  // at the bin centres within the midpoint-rule error (< 1 % of the peak) and 2 px of drawing.
  const auto figs = svg_fragments(html);
  const auto hist = std::find_if(figs.begin(), figs.end(), [](const std::string& f) {
    return f.find("Life histogram") != std::string::npos;
  });
  REQUIRE(hist != figs.end());
  const auto root = parse_xml(*hist);
  std::vector<const XmlElement*> bars;
  for (const XmlElement* e : data_group(*root).all("rect")) {
    if (e->attributes.at("fill") == "#56B4E9") bars.push_back(e);
  }
  REQUIRE(bars.size() == 40);
  const XmlElement* curve = nullptr;
  for (const XmlElement* p : data_group(*root).all("path")) {
    if (p->attributes.count("stroke") && p->attributes.at("stroke") == "#D55E00") curve = p;
  }
  REQUIRE(curve);
  std::vector<std::pair<double, double>> pts;
  const std::string& dpath = curve->attributes.at("d");
  for (const auto& m : regex_find_all(dpath, R"([ML](-?[0-9.]+) (-?[0-9.]+))")) {
    pts.push_back({std::stod(m[1]), std::stod(m[2])});
  }
  REQUIRE(pts.size() > 100);
  int compared = 0;
  // The first bin is left out: f ~ x^(beta-1) near 0 makes the midpoint rule 6 % off there.
  for (const XmlElement* b : std::vector(bars.begin() + 1, bars.end())) {
    const double xc = std::stod(b->attributes.at("x")) + std::stod(b->attributes.at("width")) / 2;
    const double top = std::stod(b->attributes.at("y"));
    for (std::size_t i = 1; i < pts.size(); ++i) {
      if (pts[i - 1].first <= xc && pts[i].first >= xc) {
        const double t = (xc - pts[i - 1].first) / (pts[i].first - pts[i - 1].first);
        const double y = pts[i - 1].second + t * (pts[i].second - pts[i - 1].second);
        CHECK(y == Approx(top).margin(2.0));
        ++compared;
        break;
      }
    }
  }
  CHECK(compared == 39);
  fs::remove_all(d);
}

TEST_CASE("input influence: Spearman rank correlations from samples.csv", "[report]") {
  // Five samples by hand. Lives 0..40 rank 1..5; input a = life (rho = 1), b falls with the
  // life (rho = -1), c = 2 1 4 3 5: d = 1 -1 1 -1 0, rho = 1 - 6*4/(5*24) = 0.8 (Spearman's
  // formula without ties); d is constant (left out).
  const fs::path d = temp_path("report_rho");
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(run_dir() / "summary.json", d / "summary.json");
  std::ofstream(d / "samples.csv") << "index,a,b,c,d,life_flights,mode,censored,failure_class\n"
                                      "0,1,9,2,7,0,clamping,0,7\n"
                                      "1,2,8,1,7,10,erosion,0,7\n"
                                      "2,3,7,4,7,20,erosion,0,8\n"
                                      "3,4,6,3,7,30,erosion,0,8\n"
                                      "4,5,5,5,7,40,erosion,0,9\n";
  REQUIRE(run("report " + d.string() + " --quiet").exit_code == 0);
  const std::string html = read_file(d / "report.html");
  const auto figs = svg_fragments(html);
  const auto bars_svg = std::find_if(figs.begin(), figs.end(), [](const std::string& f) {
    return f.find("Rank correlation of life") != std::string::npos;
  });
  REQUIRE(bars_svg != figs.end());
  const auto root = parse_xml(*bars_svg);
  const auto rects = data_group(*root).all("rect");
  REQUIRE(rects.size() == 3);  // a, b, c by |rho|; d is constant
  const double w_a = std::stod(rects[0]->attributes.at("width"));
  CHECK(std::stod(rects[1]->attributes.at("width")) == Approx(w_a).margin(0.02));
  CHECK(std::stod(rects[2]->attributes.at("width")) / w_a == Approx(0.8).margin(1e-3));
  // b's bar lies left of zero (negative rho): it ends where a's begins.
  CHECK(std::stod(rects[1]->attributes.at("x")) + std::stod(rects[1]->attributes.at("width")) ==
        Approx(std::stod(rects[0]->attributes.at("x"))).margin(0.02));
  CHECK(html.find("5 of the 5 samples (every 1), ρ = 1.00.") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("optional fields of the wrong type are skipped, never a crash or a NaN", "[report]") {
  const fs::path d = temp_path("report_junk");
  fs::remove_all(d);
  fs::create_directories(d);
  nlohmann::json s = summary_of(run_dir());
  s["reproducible"] = nullptr;
  s["kaplan_meier"] = nlohmann::json::parse(R"([{"flights": "x", "reliability": null}, 5, [1]])");
  s["life_fits"] = nlohmann::json::parse(
      R"({"weibull": {"fitted": "yes", "shape": -1}, "lognormal": [1, 2],
          "zero_life": {"fraction": "a"}})");
  s["life_histogram"] = nlohmann::json::parse(R"({"edges": [0, 1], "counts": ["a"]})");
  s["failures_by_class"] = nlohmann::json::parse(R"({"7": {"erosion": "x"}})");
  s["inputs"] = nlohmann::json::parse(R"([1, "a", null])");
  std::ofstream(d / "summary.json") << s.dump();
  const Result r = run("report " + d.string());
  REQUIRE(r.exit_code == 0);
  const std::string html = read_file(d / "report.html");
  for (const auto& svg : svg_fragments(html)) {
    REQUIRE_NOTHROW(parse_xml(svg));
    CHECK_FALSE(
        regex_contains(svg, R"( (x|y|x1|x2|y1|y2|cx|cy|r|width|height|d)="[^"]*(nan|inf))"));
  }
  CHECK(html.find("Weibull not fitted") != std::string::npos);
  fs::remove_all(d);
}
