#include "engine/config/life.hpp"

#include <fmt/format.h>

#include "distributions/cleanliness.hpp"
#include "engine/config/derived_params.hpp"
#include "engine/toml/limits.hpp"
#include "engine/toml/reader.hpp"

namespace servolife {

std::string class_name(int code) {
  return GjbClass{code}.name();
}

int read_class(const TableReader& t, std::string_view key) {
  constexpr const char* kAllowed = "a GJB420B/AS4059 class: \"000\", \"00\", 0-12";
  const std::string text =
      t.is_text(key) ? t.text(key) : std::to_string(t.integer(key, Range::closed(0, kGjbMaxCode)));
  const auto c = parse_gjb_class(text);
  if (!c) t.fail(key, fmt::format("{} is not a class; allowed: {}", quoted_text(text), kAllowed));
  return c->code;
}

ContaminationSettings read_contamination(const TableReader& t) {
  ContaminationSettings c{};
  t.text_or("standard", "GJB420B", {"GJB420B", "AS4059"});  // identical cumulative classes
  c.class_code = read_class(t, "class");
  return c;
}

MissionProfile read_mission(const TableReader& t) {
  MissionProfile m;
  for (const TableReader& p : t.array_of_tables("phase")) {
    MissionPhase phase;
    phase.name = p.text("name");
    phase.duration = p.number("duration_min", "min", Range::positive()) * 60.0;
    phase.commanded = p.boolean("commanded");
    m.phases.push_back(phase);
  }
  if (m.phases.empty()) t.fail("phase", "the mission needs at least one phase");
  return m;
}

namespace {

TrajectoryParams read_trajectory(const TableReader& t) {
  TrajectoryParams p;
  const std::string kind = t.text("kind", {"progressive", "list", "markov"});
  p.flights_per_interval = t.number("flights_per_interval", "flights", Range::at_least(1.0));
  p.horizon = t.number("horizon_flights", "flights", Range::closed(1.0, 1e12));
  if (kind == "list") {
    p.kind = TrajectoryKind::list;
    const std::vector<double> classes = t.numbers("classes", "class", Range::closed(-2, 12));
    if (classes.empty()) t.fail("classes", "needs at least one class");
    for (double c : classes) {
      if (c != static_cast<int>(c)) t.fail("classes", fmt::format("{} is not a whole class", c));
      p.classes.push_back(static_cast<int>(c));
    }
    p.start_class = p.classes.front();
    return p;
  }
  p.start_class = read_class(t, "start_class");
  p.max_class = t.has("max_class") ? read_class(t, "max_class") : kGjbMaxCode;
  p.reset_every = t.integer_or<int>("reset_every_intervals", 0, Range::at_least(0), "intervals");
  p.reset_class = t.has("reset_class") ? read_class(t, "reset_class") : p.start_class;
  if (kind == "progressive") {
    p.kind = TrajectoryKind::progressive;
    p.step = t.integer_or<int>("step", 1, Range::closed(0, 14), "classes");
  } else {
    p.kind = TrajectoryKind::markov;
    p.p_up = t.number("p_up", "-", Range::closed(0.0, 1.0));
    p.p_down = t.number("p_down", "-", Range::closed(0.0, 1.0));
    p.min_class = t.has("min_class") ? read_class(t, "min_class") : kGjbMinCode;
  }
  return p;
}

}  // namespace

LifeSettings read_life(const TableReader& t) {
  LifeSettings s;
  const std::vector<double> classes =
      t.not_in_life_model(
           "it lists the classes of `servolife life`'s table; the Monte-Carlo "
           "life follows [life.trajectory]")
          .numbers("report_classes", "class", Range::closed(-2, 12));
  for (double c : classes) {
    if (c != static_cast<int>(c)) {
      t.fail("report_classes", fmt::format("{} is not a whole class", c));
    }
    s.report_classes.push_back(static_cast<int>(c));
  }
  // Derived (engine/config/derived_params.hpp) unless given: NaN until then.
  s.max_friction = t.derived_number("max_friction_N", "N", Range::positive(), kFmaxFormula);
  // A solid's density (steel 7800, the paper's oil 1070): 1-1e5 kg/m³ keeps Eq. 50 finite.
  s.wear_density = t.number("wear_density", "kg/m³", Range::closed(1.0, 1e5));
  s.trajectory = read_trajectory(t.table("trajectory"));
  return s;
}

std::string describe_trajectory(const TrajectoryParams& t) {
  switch (t.kind) {
    case TrajectoryKind::progressive: {
      std::string s =
          fmt::format("class {}, +{} per {} flights up to class {}", class_name(t.start_class),
                      t.step, t.flights_per_interval, class_name(t.max_class));
      if (t.reset_every > 0) {
        s += fmt::format(", reset to class {} every {} intervals", class_name(t.reset_class),
                         t.reset_every);
      }
      return s;
    }
    case TrajectoryKind::list: {
      std::string s = "classes";
      for (int c : t.classes) s += fmt::format(" {}", class_name(c));
      s += fmt::format(" ({} flights each; the last holds)", t.flights_per_interval);
      return s;
    }
    case TrajectoryKind::markov:
      return fmt::format(
          "Markov chain from class {}: per {} flights up w.p. {}, down w.p. {}, within [{}, {}]",
          class_name(t.start_class), t.flights_per_interval, t.p_up, t.p_down,
          class_name(t.min_class), class_name(t.max_class));
  }
  return "";
}

}  // namespace servolife
