#include "engine/deterministic/figures.hpp"
#include "engine/deterministic/command_inputs.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "distributions/cleanliness.hpp"
#include "engine/deterministic/model_guard.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/json.hpp"
#include "engine/util/units.hpp"

namespace servolife {

PrintedIndices printed_indices(std::size_t n, std::size_t max_points) {
  PrintedIndices out;
  if (n > max_points && max_points >= 2) {
    out.stride = (n - 1 + (max_points - 2)) / (max_points - 1);  // ceil((n - 1)/(max - 1))
  }
  for (std::size_t i = 0; i < n; i += out.stride) out.index.push_back(i);
  if (n > 0 && (n - 1) % out.stride != 0) out.index.push_back(n - 1);
  return out;
}

std::vector<double> printed(const std::vector<double>& v, const PrintedIndices& p) {
  std::vector<double> out;
  out.reserve(p.index.size());
  for (std::size_t i : p.index) out.push_back(v[i]);
  return out;
}

PrintedSeries decimate(const PressureSeries& s, std::size_t max_points) {
  const PrintedIndices p = printed_indices(s.t.size(), max_points);
  return {{printed(s.t, p), printed(s.Ps, p)}, p.stride};
}

NominalStep nominal_step(const Config& c, const std::optional<double>& current, ValveModel model) {
  const Demand d = demand_at(c.demand, current);
  return guard_model(c, "step response", step_response_inputs(), [&] {
    return NominalStep{d, step_response(c.valve, d, c.criteria, c.solver, model)};
  });
}

namespace {

using units::kMm;
using units::kUm;

Curve erosion_curve(const DegradationModel& m, int class_code, const std::string& vs) {
  const ErosionParams& e = m.erosion;
  const double mdot = particle_mass_flow(e, GjbClass{class_code});
  const ErosionKernel zero = make_erosion_kernel(e, e.operating_offset);
  Curve c;
  c.y_label = "erosion rate [kg/(m²·s)]";
  if (vs == "offset") {
    c.figure = "Fig. 14";
    c.x_label = "deflector offset [mm]";
    for (int i = 0; i <= 24; ++i) {
      const double s = 0.005 * i * kMm;
      c.x.push_back(s / kMm);
      c.y.push_back(erosion_rate_quadrature(make_erosion_kernel(e, s), e.size, mdot));
    }
  } else if (vs == "diameter") {
    c.figure = "Fig. 15 (single-size particles at the class's mass flow)";
    c.x_label = "particle diameter [µm]";
    for (double d : {1., 3., 5., 7., 8., 10., 15., 20., 25., 50., 60., 70., 80., 90., 100.}) {
      const double size = d * kUm;
      c.x.push_back(d);
      c.y.push_back(erosion_rate(zero, std::span<const double>(&size, 1), mdot));
    }
  } else if (vs == "concentration") {
    c.figure = "Fig. 16 (50 µm particles)";
    c.x_label = "particle mass flow [kg/s]";
    const double size = 50 * kUm;
    for (double q = 0.625e-14; q < 3.3e-12; q *= 2) {
      c.x.push_back(q);
      c.y.push_back(erosion_rate(zero, std::span<const double>(&size, 1), q));
    }
  } else {
    c.figure = "Fig. 17";
    c.x_label = "GJB420B class";
    for (int k = 1; k <= 10; ++k) {
      c.x.push_back(k);
      c.y.push_back(erosion_rate_quadrature(zero, e.size, particle_mass_flow(e, GjbClass{k})));
    }
  }
  return c;
}

Curve clamping_curve(const DegradationModel& m, int class_code, const std::string& vs) {
  const ClampingParams& p = m.clamping;
  const ModifiedLognormal& dist = m.clamping_particles;
  const auto term = [&](double d, int k) {
    const double nn = class_particles_per_m3(k);
    const double qt = class_leaked_volume(p, dist, nn, m.static_time);
    return clamping_friction(p, diameter_term(p, dist, d, nn, qt));
  };
  Curve c;
  c.y_label = "clamping friction Ff1 [N]";
  if (vs == "diameter") {
    c.figure = "Fig. 21 (terms of Eq. 47 at the config's class)";
    c.x_label = "particle diameter [µm]";
    for (int d = 1; d <= 10; ++d) {
      c.x.push_back(d);
      c.y.push_back(term(d * kUm, class_code));
    }
  } else if (vs == "concentration") {
    c.figure = "Fig. 22 (the 3 µm term against the class's N(>1 µm))";
    c.x_label = "particles > 1 µm per 100 mL";
    for (int k = 1; k <= 11; k += 2) {
      c.x.push_back(gjb420b_counts_per_100mL(GjbClass{k})[0]);
      c.y.push_back(term(3 * kUm, k));
    }
  } else {
    c.figure = "Fig. 23 / Table 3";
    c.x_label = "GJB420B class";
    for (int k = 1; k <= 12; ++k) {
      const double nn = class_particles_per_m3(k);
      c.x.push_back(k);
      c.y.push_back(clamping_friction(p, clamping_force(p, dist, nn, m.static_time)));
    }
  }
  return c;
}

Curve gain_curve(const DegradationModel& m, const std::string& vs) {
  Curve c;
  c.y_label = "pilot pressure gain kp [Pa/m]";
  if (vs == "spacing") {
    if (!(m.gain.eq32.p1 > 0.0)) {
      throw InputError("curves gain --vs spacing needs a [pilot_gain.eq32] table in the config");
    }
    c.figure = "Fig. 10 (Eq. 32)";
    c.x_label = "receiver spacing e [mm]";
    for (int i = 0; i <= 20; ++i) {
      const double e = (0.1 + 0.005 * i) * kMm;
      c.x.push_back(e / kMm);
      c.y.push_back(pressure_gain_eq32(m.gain.eq32, e));
    }
  } else {
    c.figure = "kp(Le) of the configured gain model";
    c.x_label = "erosion length Le [mm]";
    const double top = std::min(max_erosion_length(m.gain), 0.1 * kMm);
    for (int i = 0; i <= 20; ++i) {
      const double le = top * i / 20.0;
      c.x.push_back(le / kMm);
      c.y.push_back(pilot_gain(m.gain, le));
    }
  }
  return c;
}

}  // namespace

const std::vector<std::string>& curve_kinds(const std::string& model) {
  static const std::map<std::string, std::vector<std::string>> kAllowed = {
      {"erosion", {"offset", "diameter", "concentration", "class"}},
      {"clamping", {"diameter", "concentration", "class"}},
      {"gain", {"spacing", "erosion-length"}}};
  const auto it = kAllowed.find(model);
  if (it == kAllowed.end()) {
    throw InputError(
        fmt::format("{}: not a degradation model; allowed: erosion, clamping, gain", model));
  }
  return it->second;
}

Curve degradation_curve(const DegradationModel& m, int class_code, const std::string& model,
                        const std::string& vs) {
  const auto& allowed = curve_kinds(model);
  if (std::find(allowed.begin(), allowed.end(), vs) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw InputError(fmt::format("--vs {}: not a curve of {}; allowed: {}", vs, model, list));
  }
  return model == "erosion"    ? erosion_curve(m, class_code, vs)
         : model == "clamping" ? clamping_curve(m, class_code, vs)
                               : gain_curve(m, vs);
}

}  // namespace servolife
