// The SVG chart builder: nice ticks, tick labels, scaling of linear and log axes, escaping,
// and the chart types (line, step, band, scatter, histogram, stacked/whisker/tornado bars).
// Expected values are worked by hand from the definitions (Heckbert's nice numbers, linear and
// logarithmic maps); pixel comparisons allow 0.01 px for the two-decimal coordinates.
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/report/svg_plot.hpp"
#include "regex_support.hpp"
#include "test_report_xml.hpp"

using namespace servolife;
using namespace servolife::svg;
using servolife::test::data_group;
using servolife::test::parse_xml;
using servolife::test::regex_find_all;
using servolife::test::XmlElement;

namespace {

// The numbers of an SVG path's d attribute, as (x, y) pairs, and the number of M commands.
std::vector<std::pair<double, double>> path_points(const std::string& d, int* moves = nullptr) {
  std::vector<std::pair<double, double>> pts;
  int m = 0;
  for (const auto& g : regex_find_all(d, R"(([ML])(-?[0-9.]+) (-?[0-9.]+))")) {
    m += g[1] == "M";
    pts.push_back({std::stod(g[2]), std::stod(g[3])});
  }
  if (moves) *moves = m;
  return pts;
}

// The data paths of a chart: <path> elements with a stroke (lines), in document order.
std::vector<const XmlElement*> stroked_paths(const XmlElement& root) {
  std::vector<const XmlElement*> out;
  for (const XmlElement* p : data_group(root).all("path")) {
    if (p->attributes.count("stroke") && p->attributes.at("stroke") != "none") out.push_back(p);
  }
  return out;
}

double attr(const XmlElement* e, const std::string& key) {
  return std::stod(e->attributes.at(key));
}

// Data bars: <rect> elements other than the background and the clip rectangle.
std::vector<const XmlElement*> bars(const XmlElement& root, const std::string& fill) {
  std::vector<const XmlElement*> out;
  for (const XmlElement* r : data_group(root).all("rect")) {
    if (r->attributes.count("fill") && r->attributes.at("fill") == fill) out.push_back(r);
  }
  return out;
}

}  // namespace

TEST_CASE("nice numbers are 1, 2, 5 or 10 times a power of ten", "[svg]") {
  // Heckbert (Graphics Gems, 1990): round picks the nearest, ceil the next one up.
  CHECK(nice_number(123.0, false) == Approx(200.0));
  CHECK(nice_number(123.0, true) == Approx(100.0));
  CHECK(nice_number(0.0042, true) == Approx(0.005));
  CHECK(nice_number(7.5, true) == Approx(10.0));
  CHECK(nice_number(2.0, false) == Approx(2.0));
}

TEST_CASE("linear ticks cover the range at a nice step", "[svg]") {
  // 0..14294 with target 6: step 5000 (4 ticks, 95 % of the axis used) beats 2000 (9 ticks).
  const auto t = linear_ticks(0.0, 14294.0);
  REQUIRE(t.size() == 4);
  CHECK(t.front() == 0.0);
  CHECK(t.back() == Approx(15000.0));
  for (std::size_t i = 1; i < t.size(); ++i) CHECK(t[i] - t[i - 1] == Approx(5000.0));
  // 0..107000: step 20000 (7 ticks to 120000) wastes less axis than 50000 (4 ticks to 150000).
  const auto w = linear_ticks(0.0, 107000.0);
  REQUIRE(w.size() == 7);
  CHECK(w.back() == Approx(120000.0));
  // 0..1: step 0.2, six ticks ending exactly on 1.
  const auto u = linear_ticks(0.0, 1.0);
  REQUIRE(u.size() == 6);
  CHECK(u[3] == Approx(0.6));
  CHECK(u.back() == Approx(1.0));
  // A range not starting at zero: -3.7..12.2 -> step 5 from -5 to 15.
  const auto v = linear_ticks(-3.7, 12.2);
  CHECK(v.front() == Approx(-5.0));
  CHECK(v.back() == Approx(15.0));
  CHECK(v[1] == Approx(0.0));
  CHECK(v[1] == 0.0);  // exactly zero, not -1e-17
}

TEST_CASE("log ticks: decades, or 1-2-5 over a short range", "[svg]") {
  const auto d = log_ticks(1.0, 1e5);
  REQUIRE(d.size() == 6);
  CHECK(d[2] == Approx(100.0));
  const auto f = log_ticks(1.0, 100.0);
  REQUIRE(f.size() == 7);  // 1 2 5 10 20 50 100
  CHECK(f[1] == Approx(2.0));
  CHECK(f[5] == Approx(50.0));
}

TEST_CASE("tick labels carry the step's decimals and powers of ten", "[svg]") {
  CHECK(tick_label(0.25, 0.05) == "0.25");
  CHECK(tick_label(0.4, 0.2) == "0.4");
  CHECK(tick_label(5000.0, 5000.0) == "5000");
  CHECK(tick_label(15000.0, 5000.0) == "15\u202f000");  // SI narrow space grouping
  CHECK(tick_label(0.0, 1e9) == "0");
  CHECK(tick_label(6.5e10, 5e9) == "6.5×10¹⁰");
  CHECK(tick_label(1e-9, 1e-9) == "10⁻⁹");
  CHECK(tick_label(2e6, 1e6) == "2×10⁶");
}

TEST_CASE("text is escaped for XML", "[svg]") {
  CHECK(escape_xml("B10 <life> & \"R\" 'x'") == "B10 &lt;life&gt; &amp; &quot;R&quot; &#39;x&#39;");
  CHECK(escape_xml(std::string("a\x01"
                               "b")) == "ab");  // control characters are not XML
  Chart c("<script>alert(1)</script> & co", {"x [m]"}, {"y [s]"});
  c.line("a \"quoted\" <name>", {0, 1}, {0, 1});
  const std::string s = c.render();
  CHECK(s.find("<script>") == std::string::npos);
  CHECK(s.find("&lt;script&gt;") != std::string::npos);
  REQUIRE_NOTHROW(parse_xml(s));
}

TEST_CASE("a linear axis maps data linearly and y points up", "[svg]") {
  Chart c("lin", Axis("x [m]").range(0.0, 10.0), Axis("y [m]").range(0.0, 1.0));
  c.line("l", {0, 5, 10}, {0, 0.25, 1});
  const auto root = parse_xml(c.render(600, 300));
  const auto paths = stroked_paths(*root);
  REQUIRE(paths.size() == 1);
  const auto p = path_points(paths[0]->attributes.at("d"));
  REQUIRE(p.size() == 3);
  CHECK(p[1].first == Approx((p[0].first + p[2].first) / 2).margin(0.01));
  CHECK(p[1].second == Approx(p[0].second + 0.25 * (p[2].second - p[0].second)).margin(0.01));
  CHECK(p[2].second < p[0].second);  // larger y is higher on the screen
}

TEST_CASE("a log axis maps decades to equal distances", "[svg]") {
  Chart c("log", {"N [flights]", Scale::log}, {"y [–]"});
  c.line("l", {1, 10, 100, 50}, {0, 1, 2, 3});
  const auto root = parse_xml(c.render());
  const auto p = path_points(stroked_paths(*root)[0]->attributes.at("d"));
  REQUIRE(p.size() == 4);
  CHECK(p[1].first - p[0].first == Approx(p[2].first - p[1].first).margin(0.01));
  // 50 sits at log10(50) = 1.699 decades: 0.699 of the way from 10 to 100.
  CHECK((p[3].first - p[1].first) / (p[2].first - p[1].first) ==
        Approx(std::log10(5.0)).margin(1e-3));
  // Decade tick labels on the x axis.
  int decade_labels = 0;
  for (const XmlElement* t : root->all("text"))
    decade_labels += t->text == "10" || t->text == "100";
  CHECK(decade_labels == 2);
}

TEST_CASE("non-finite and off-scale points break the line, never reach the SVG", "[svg]") {
  Chart c("gaps", {"x [–]", Scale::log}, {"y [–]"});
  c.line("l", {1, 2, 0, 4, 5, 6}, {1, 2, 3, std::nan(""), 5, 6});  // x=0 unusable on a log axis
  c.scatter("s", {1, std::numeric_limits<double>::infinity()}, {1, 2});
  const std::string s = c.render();
  CHECK(s.find("nan") == std::string::npos);
  CHECK(s.find("inf") == std::string::npos);
  const auto root = parse_xml(s);
  int moves = 0;
  const auto p = path_points(stroked_paths(*root)[0]->attributes.at("d"), &moves);
  CHECK(p.size() == 4);  // (1,1) (2,2) | (5,5) (6,6)
  CHECK(moves == 2);
  CHECK(data_group(*root).all("circle").size() == 1);
}

TEST_CASE("a step line holds each value until the next x", "[svg]") {
  Chart c("step", Axis("x").range(0.0, 3.0), Axis("y").range(0.0, 1.0));
  c.step_line("s", {0, 1, 2}, {1.0, 0.5, 0.25});
  const auto root = parse_xml(c.render());
  const auto p = path_points(stroked_paths(*root)[0]->attributes.at("d"));
  REQUIRE(p.size() == 5);  // (0,1) (1,1) (1,.5) (2,.5) (2,.25)
  CHECK(p[1].second == Approx(p[0].second));
  CHECK(p[2].first == Approx(p[1].first));
  CHECK(p[3].second == Approx(p[2].second));
}

TEST_CASE("a band is a closed area between its bounds, legend names each series", "[svg]") {
  Chart c("band", {"x"}, {"y"});
  c.band("90 % band", {0, 1, 2}, {0, 1, 2}, {1, 2, 3});
  c.line("estimate", {0, 1, 2}, {0.5, 1.5, 2.5});
  const auto root = parse_xml(c.render());
  const XmlElement* area = nullptr;
  for (const XmlElement* p : root->all("path")) {
    if (p->attributes.at("fill") != "none") area = p;
  }
  REQUIRE(area);
  const std::string d = area->attributes.at("d");
  CHECK(d.back() == 'Z');
  CHECK(path_points(d).size() == 6);
  std::vector<std::string> texts;
  for (const XmlElement* t : root->all("text")) texts.push_back(t->text);
  CHECK(std::count(texts.begin(), texts.end(), "90 % band") == 1);
  CHECK(std::count(texts.begin(), texts.end(), "estimate") == 1);
}

TEST_CASE("histogram bars span their edges with heights proportional to counts", "[svg]") {
  Chart c("hist", {"N [flights]"}, Axis("count").range(0.0, 10.0));
  Style s;
  s.color = "#123456";
  c.histogram("h", {0, 100, 200, 300}, {2, 10, 5}, s);
  const auto root = parse_xml(c.render());
  const auto r = bars(*root, "#123456");
  REQUIRE(r.size() == 3);
  CHECK(attr(r[0], "width") == Approx(attr(r[1], "width")).margin(0.01));
  CHECK(attr(r[0], "x") + attr(r[0], "width") == Approx(attr(r[1], "x")).margin(0.01));
  CHECK(attr(r[0], "height") / attr(r[1], "height") == Approx(0.2).margin(1e-3));
  CHECK(attr(r[2], "height") / attr(r[1], "height") == Approx(0.5).margin(1e-3));
}

TEST_CASE("stacked bars start where the series below ends, whiskers are drawn", "[svg]") {
  BarChart c("stack", {"6", "7"}, "class", Axis("failures [–]").range(0.0, 8.0),
             BarChart::Layout::stacked);
  Style a, b;
  a.color = "#aa0000";
  b.color = "#00aa00";
  c.add({"erosion", {1, 2}, {}, {}, {}, a});
  c.add({"clamping", {3, 4}, {}, {0.5, 5.0}, {3.5, 7.0}, b});
  const std::string s = c.render();
  const auto root = parse_xml(s);
  const auto ra = bars(*root, "#aa0000"), rb = bars(*root, "#00aa00");
  REQUIRE(ra.size() == 2);
  REQUIRE(rb.size() == 2);
  // Bar tops in pixels: series b's bottom edge is series a's top edge (y grows downwards).
  CHECK(attr(rb[0], "y") + attr(rb[0], "height") == Approx(attr(ra[0], "y")).margin(0.01));
  CHECK(attr(rb[1], "height") / attr(ra[1], "height") == Approx(2.0).margin(1e-3));
  // Two whiskers of three lines each (stem and caps), in the whisker colour.
  CHECK(std::count(s.begin(), s.end(), '\n') > 0);
  int whisker_lines = 0;
  for (const XmlElement* l : root->all("line"))
    whisker_lines += l->attributes.at("stroke") == "#222";
  CHECK(whisker_lines == 6);
}

TEST_CASE("horizontal bars from a baseline make a tornado chart", "[svg]") {
  BarChart c("tornado", {"clearance h", "eccentricity"}, "input", {"B10 life [flights]"},
             BarChart::Layout::overlaid, true);
  Style lo, hi;
  lo.color = "#111111";
  hi.color = "#999999";
  c.add({"input at 5th percentile", {3000, 4500}, {5000, 5000}, {}, {}, lo});
  c.add({"input at 95th percentile", {8000, 5200}, {5000, 5000}, {}, {}, hi});
  c.reference("nominal B10", 5000);
  const auto root = parse_xml(c.render());
  const auto rl = bars(*root, "#111111"), rh = bars(*root, "#999999");
  REQUIRE(rl.size() == 2);
  REQUIRE(rh.size() == 2);
  // Both bars of a category meet at the baseline 5000 and extend in opposite directions.
  CHECK(attr(rl[0], "x") + attr(rl[0], "width") == Approx(attr(rh[0], "x")).margin(0.01));
  CHECK(attr(rh[0], "width") / attr(rl[0], "width") == Approx(3000.0 / 2000.0).margin(1e-3));
  CHECK(attr(rl[0], "y") == Approx(attr(rh[0], "y")));  // same row
  CHECK(attr(rl[1], "y") > attr(rl[0], "y"));           // categories down the side
  bool label = false;
  for (const XmlElement* t : root->all("text")) label |= t->text == "clearance h";
  CHECK(label);
}

TEST_CASE("grouped bars with whisker intervals sit side by side", "[svg]") {
  // The Sobol-index chart shape: first-order and total index per input with intervals.
  BarChart c("sobol", {"h", "e1", "kp"}, "input", Axis("Sobol index [–]").range(0.0, 1.0));
  Style s1, s2;
  s1.color = "#0000aa";
  s2.color = "#aa00aa";
  c.add({"first order S", {0.5, 0.2, 0.05}, {}, {0.4, 0.1, 0.0}, {0.6, 0.3, 0.1}, s1});
  c.add({"total ST", {0.6, 0.3, 0.1}, {}, {0.5, 0.2, 0.05}, {0.7, 0.4, 0.15}, s2});
  const auto root = parse_xml(c.render());
  const auto r1 = bars(*root, "#0000aa"), r2 = bars(*root, "#aa00aa");
  REQUIRE(r1.size() == 3);
  CHECK(attr(r2[0], "x") == Approx(attr(r1[0], "x") + attr(r1[0], "width")).margin(0.01));
  CHECK(attr(r1[0], "height") / attr(r2[0], "height") == Approx(0.5 / 0.6).margin(1e-3));
}
