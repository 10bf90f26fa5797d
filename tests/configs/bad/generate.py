#!/usr/bin/env python3
"""Regenerates the bad-config corpus (tests/configs/bad/*.toml) from the shipped configs.

Each case is a shipped config with one defect. Its header states what the error message must
contain (`# expect:` lines, checked by tests/test_bad_configs.cpp); `{line}` in an expectation
is the 1-based line of the defect in the written file, `{file}` the file's name.
Run from the repository root: python3 tests/configs/bad/generate.py
"""
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[3]
OUT = pathlib.Path(__file__).resolve().parent
BASE = {"b": "configs/baseline.toml", "u": "configs/uq-baseline.toml"}

# name, base, defect description, [(from, to)], [expected fragments]
# A "to" of None deletes the "from" text. The defect's line is that of the first "to" (or of
# the text after a deletion).
CASES = [
    # --- wrong types -------------------------------------------------------------------------
    ("type_string_for_number", "b", "a number given as a string",
     [("Kt = 2.122 ", 'Kt = "2.122" ')],
     ["{file}:{line}", "valve.torque_motor.Kt", "expected a number in N·m/A", '"2.122"']),
    ("type_bool_for_number", "b", "a boolean where a number is required",
     [("Bv = 60.0 ", "Bv = true ")],
     ["{file}:{line}", "valve.spool.Bv", "expected a number", "a boolean true"]),
    ("type_array_for_number", "b", "an array where a number is required",
     [("kp = 6.0e10 ", "kp = [6.0e10] ")],
     ["{file}:{line}", "valve.jet_amplifier.kp", "expected a number", "an array"]),
    ("type_number_for_string", "b", "a number where one of a few strings is required",
     [('friction_model = "constant"', "friction_model = 1")],
     ["{file}:{line}", "valve.spool.friction_model", "expected a string", '"constant", "coulomb"',
      "an integer 1"]),
    ("type_integer_for_boolean", "b", "an integer where a boolean is required",
     [("duration_min = 5.0\ncommanded = true", "duration_min = 5.0\ncommanded = 1")],
     ["{file}:", "mission.phase[0].commanded", "expected true or false", "an integer 1"]),
    ("type_float_for_integer", "b", "a float where an integer is required",
     [("max_rebounds = 3 ", "max_rebounds = 3.5 ")],
     ["{file}:{line}", "erosion.max_rebounds", "expected an integer", "a float 3.5"]),
    ("type_string_for_array", "b", "a string where an array of numbers is required",
     [("report_classes = [6, 7, 8]", 'report_classes = "6, 7, 8"')],
     ["{file}:{line}", "life.report_classes", "expected an array of numbers", '"6, 7, 8"']),
    ("type_date_for_number", "b", "a date where a number is required",
     [("horizon_s = 0.15 ", "horizon_s = 1979-05-27 ")],
     ["{file}:{line}", "solver.horizon_s", "expected a number in s", "a date/time"]),
    ("type_number_for_table", "b", "a value where a table is required",
     [("[valve.torque_motor]\n", "demand = 60.0\n\n[valve.torque_motor]\n"),
      ("[demand]\ncurrent_mA = 60.0    # mA   step command (paper Fig. 3)\n"
       "pressure_MPa = 21.0  # MPa  demanded brake pressure at that command (paper Fig. 3)\n",
       None)],
     ["{file}:", "'demand'", "expected a table", "a float"]),
    ("type_string_array_element", "b", "an array with a string element",
     [("f_alpha = [0.0, 0.8, 1.0, 0.5, 0.4]", 'f_alpha = [0.0, 0.8, "1.0", 0.5, 0.4]')],
     ["{file}:{line}", "erosion.f_alpha", "element 2", "a string", "expected a number"]),
    # --- units and ranges --------------------------------------------------------------------
    ("clearance_zero", "b", "a zero radial clearance",
     [("clearance_um = 3.0 ", "clearance_um = 0.0 ")],
     ["{file}:{line}", "clamping.geometry.clearance_um", "value 0 µm", "allowed: > 0"]),
    ("clearance_negative", "b", "a negative radial clearance",
     [("clearance_um = 3.0 ", "clearance_um = -3.0 ")],
     ["{file}:{line}", "clamping.geometry.clearance_um", "value -3 µm", "allowed: > 0"]),
    ("spool_mass_negative", "b", "a negative spool mass",
     [("mv = 0.012 ", "mv = -0.012 ")],
     ["{file}:{line}", "valve.spool.mv", "value -0.012 kg", "allowed: [1e-06, 1000]"]),
    ("oil_density_zero", "b", "a zero oil density",
     [("rho = 1070.0 ", "rho = 0 ")],
     ["{file}:{line}", "valve.flow.rho", "value 0 kg/m³", "allowed: [1, 100000]"]),
    ("wear_density_negative", "b", "a negative wear density",
     [("wear_density = 7800.0 ", "wear_density = -7800.0 ")],
     ["{file}:{line}", "life.wear_density", "value -7800 kg/m³", "allowed: [1, 100000]"]),
    ("discharge_coefficient_above_one", "b", "a discharge coefficient above 1",
     [("Cv = 0.62 ", "Cv = 1.5 ")],
     ["{file}:{line}", "valve.flow.Cv", "value 1.5", "allowed: (0, 1]"]),
    ("current_zero", "b", "a zero step current",
     [("current_mA = 60.0 ", "current_mA = 0.0 ")],
     ["{file}:{line}", "demand.current_mA", "value 0 mA", "allowed: (0, 1000]"]),
    ("value_nan", "b", "a NaN value",
     [("Ja = 4.0e-7 ", "Ja = nan ")],
     ["{file}:{line}", "valve.torque_motor.Ja", "value nan kg·m²", "allowed: [1e-12, 1]"]),
    ("value_infinite", "b", "an infinite bulk modulus",
     [("E = 1.0e9 ", "E = inf ")],
     ["{file}:{line}", "valve.flow.E", "value inf Pa", "allowed: [100000, 1000000000000]"]),
    ("solver_tolerance_zero", "b", "a zero absolute tolerance",
     [("abs_tol = 1.0e-9 ", "abs_tol = 0.0 ")],
     ["{file}:{line}", "solver.abs_tol", "value 0", "allowed: [1e-14, 0.01]"]),
    ("mission_phase_zero_duration", "b", "a mission phase of zero duration",
     [("duration_min = 100.0", "duration_min = 0.0")],
     ["{file}:{line}", "mission.phase[4].duration_min", "value 0 min", "allowed: > 0"]),
    ("overshoot_limit_zero", "b", "a zero overshoot limit",
     [("overshoot_max = 0.25 ", "overshoot_max = 0.0 ")],
     ["{file}:{line}", "criteria.overshoot_max", "value 0", "allowed: (0, 10)"]),
    ("max_rebounds_too_many", "b", "more rebounds than allowed",
     [("max_rebounds = 3 ", "max_rebounds = 50 ")],
     ["{file}:{line}", "erosion.max_rebounds", "value 50", "allowed: [0, 20]"]),
    ("count_reference_size_not_in_table", "b", "a count reference size not in GJB420B",
     [("count_reference_size_um = 5.0", "count_reference_size_um = 7.0")],
     ["{file}:{line}", "erosion.particles.count_reference_size_um", "7 µm",
      "allowed: 1, 5, 15, 25, 50, 100"]),
    # --- cross-field checks ------------------------------------------------------------------
    ("ka_not_above_km", "b", "Ka <= Km (statically unstable armature)",
     [("Ka = 40.0 ", "Ka = 10.0 ")],
     ["{file}:{line}", "valve.torque_motor.Ka", "Ka = 10", "must exceed Km = 15"]),
    ("return_above_supply", "b", "return pressure above supply pressure",
     [("Pr = 0.5e6 ", "Pr = 25.0e6 ")],
     ["{file}:", "valve.flow.Ph", "Ph = 21000000 Pa", "must exceed the return pressure Pr = 25000000"]),
    ("stroke_below_overlap", "b", "spool stroke below the overlap",
     [("stroke = 2.0e-4 ", "stroke = 1.0e-6 ")],
     ["{file}:{line}", "valve.spool.stroke", "1e-06 m", "must exceed the overlap x0 = 5e-06 m"]),
    ("linear_model_unstable", "b", "an unstable linear model (Routh) with the printed kc sign",
     [("kc = 1.1e-13 ", "kc = 1.0e-8 "), ('kc_sign = "physical"', 'kc_sign = "printed"')],
     ["{file}:{line}", "valve.linear.kc", "unstable", "Routh", "lower kc"]),
    ("demand_above_supply", "b", "demanded pressure above the supply pressure",
     [("pressure_MPa = 21.0 ", "pressure_MPa = 30.0 ")],
     ["{file}:{line}", "demand.pressure_MPa", "30 MPa", "exceeds the supply pressure Ph = 21 MPa"]),
    ("output_step_above_horizon", "b", "an output step longer than the horizon",
     [("output_step_s = 1.0e-4 ", "output_step_s = 1.0 ")],
     ["{file}:{line}", "solver.output_step_s", "output step 1 s", "must not exceed horizon_s = 0.15 s"]),
    ("eccentricity_not_below_clearance", "b", "eccentricity equal to the clearance",
     [("eccentricity_um = 0.6 ", "eccentricity_um = 3.0 ")],
     ["{file}:{line}", "clamping.geometry.eccentricity_um", "3 µm",
      "below the clearance h = 3 µm"]),
    ("crushing_strain_above_one", "b", "a crushing stress so high that s >= 1 (Eq. 37)",
     [("crushing_stress_GPa = 1.206", "crushing_stress_GPa = 7.0")],
     ["{file}:{line}", "clamping.materials.crushing_stress_GPa", "s = ", "must be below 1"]),
    ("outlet_above_inlet", "b", "jet outlet pressure above the inlet pressure",
     [("outlet_pressure_MPa = 0.5 ", "outlet_pressure_MPa = 22.0 ")],
     ["{file}:{line}", "erosion.jet.outlet_pressure_MPa", "22 MPa", "below the inlet pressure pi = 21"]),
    ("interception_above_one", "b", "a system flow too small for Eq. 42 (epsilon > 1)",
     [("system_flow_L_min = 1.0 ", "system_flow_L_min = 1.0e-7 ")],
     ["{file}:{line}", "clamping.flow.system_flow_L_min", "exceeds 1", "Eq. 42"]),
    ("impact_angles_not_increasing", "b", "impact angles out of order",
     [("impact_angle_deg = [0.0, 20.0, 30.0, 45.0, 90.0]",
       "impact_angle_deg = [0.0, 30.0, 20.0, 45.0, 90.0]")],
     ["{file}:{line}", "erosion.impact_angle_deg", "strictly increasing", "element 2 = 20 deg"]),
    ("f_alpha_length_mismatch", "b", "f_alpha and impact_angle_deg of different lengths",
     [("f_alpha = [0.0, 0.8, 1.0, 0.5, 0.4]", "f_alpha = [0.0, 0.8, 1.0, 0.5]")],
     ["{file}:{line}", "erosion.f_alpha", "has 4 values", "5 angles"]),
    ("gain_curve_increasing", "b", "a gain curve that rises with erosion",
     [("kp_Pa_per_m = [6.0e10, 5.2764e10, 4.7455e10, 4.4808e10]",
       "kp_Pa_per_m = [6.0e10, 5.2764e10, 5.4e10, 4.4808e10]")],
     ["{file}:{line}", "pilot_gain.curve.kp_Pa_per_m", "strictly decreasing", "element 2"]),
    ("gain_curve_not_from_zero", "b", "a gain curve that does not start at Le = 0",
     [("erosion_length_mm = [0.0, 0.0395,", "erosion_length_mm = [0.01, 0.0395,")],
     ["{file}:{line}", "pilot_gain.curve.erosion_length_mm", "must start at 0"]),
    ("gain_model_table_missing", "b", 'model = "curve" without a [pilot_gain.curve] table',
     [("[pilot_gain.curve]\n", None),
      ("erosion_length_mm = [0.0, 0.0395, 0.0515, 0.0624]", "# (curve removed)"),
      ("kp_Pa_per_m = [6.0e10, 5.2764e10, 4.7455e10, 4.4808e10]", "# (curve removed)")],
     ["{file}:", "pilot_gain.model", "needs a [pilot_gain.curve] table"]),
    ("fit_b_and_b", "b", "both B and fit_B = true",
     [("B = 0.39 ", "fit_B = true\nB = 0.39 ")],
     ["{file}:", "clamping.particles.B", "either B or fit_B"]),
    # --- probabilities, classes, trajectory --------------------------------------------------
    ("probability_above_one", "u", "a Markov step probability above 1",
     [("p_up = 0.35 ", "p_up = 1.35 ")],
     ["{file}:{line}", "life.trajectory.p_up", "value 1.35", "allowed: [0, 1]"]),
    ("probability_negative", "u", "a negative Markov step probability",
     [("p_down = 0.15 ", "p_down = -0.15 ")],
     ["{file}:{line}", "life.trajectory.p_down", "value -0.15", "allowed: [0, 1]"]),
    ("probabilities_sum_above_one", "u", "p_up + p_down > 1",
     [("p_up = 0.35 ", "p_up = 0.95 ")],
     ["{file}:", "life.trajectory.p_down", "p_up + p_down = 1.1", "exceeds 1"]),
    ("confidence_one", "u", "a confidence level of 1",
     [("confidence = 0.90 ", "confidence = 1.0 ")],
     ["{file}:{line}", "monte_carlo.confidence", "value 1", "allowed: (0, 1)"]),
    ("class_above_standard", "b", "a contamination class beyond the standard's 12",
     [("class = 7 ", "class = 13 ")],
     ["{file}:{line}", "contamination.class", "value 13", "allowed: [0, 12]"]),
    ("class_unknown_string", "b", "a class name that is not in the standard",
     [("class = 7 ", 'class = "7A" ')],
     ["{file}:{line}", "contamination.class", '"7A" is not a class', '"000", "00", 0-12']),
    ("start_class_above_standard", "b", "a trajectory start class beyond the standard",
     [("start_class = 2 ", "start_class = 14 ")],
     ["{file}:{line}", "life.trajectory.start_class", "value 14", "allowed: [0, 12]"]),
    ("max_class_below_start", "b", "max_class below start_class",
     [("max_class = 8 ", "max_class = 1 ")],
     ["{file}:{line}", "life.trajectory.max_class", "start class 2 is above max_class 1"]),
    ("min_class_above_start", "u", "a Markov min_class above start_class",
     [("min_class = 4 ", "min_class = 8 ")],
     ["{file}:{line}", "life.trajectory.min_class", "is below min_class 8"]),
    ("list_class_fractional", "b", "a trajectory list with a fractional class",
     [('kind = "progressive" ', 'kind = "list"\nclasses = [2, 3.5, 4] '),
      ("start_class = 2 ", "#"), ("max_class = 8 ", "#")],
     ["{file}:{line@\\nclasses = }", "life.trajectory.classes", "3.5 is not a whole class"]),
    ("list_empty", "b", "an empty trajectory list",
     [('kind = "progressive" ', 'kind = "list"\nclasses = [] '),
      ("start_class = 2 ", "#"), ("max_class = 8 ", "#")],
     ["{file}:{line@\\nclasses = }", "life.trajectory.classes", "needs at least one class"]),
    ("flights_per_interval_fraction", "b", "less than one flight per interval",
     [("flights_per_interval = 1000 ", "flights_per_interval = 0.5 ")],
     ["{file}:{line}", "life.trajectory.flights_per_interval", "value 0.5", "allowed: >= 1"]),
    ("horizon_zero", "b", "a zero life horizon",
     [("horizon_flights = 1.0e6 ", "horizon_flights = 0.0 ")],
     ["{file}:{line}", "life.trajectory.horizon_flights", "value 0", "allowed: [1, 1000000000000]"]),
    ("too_many_intervals", "b", "a horizon of 1e12 flights walked in intervals of 1 flight",
     [("flights_per_interval = 1000 ", "flights_per_interval = 1 "),
      ("horizon_flights = 1.0e6 ", "horizon_flights = 1.0e12 ")],
     ["{file}:{line@horizon_flights = 1.0e12}", "life.trajectory.horizon_flights",
      "= 1e+12 intervals", "at most 1e+06 allowed"]),
    ("sampled_too_many_intervals", "u", "an uncertain interval length down to 1 flight over a 2e6-flight horizon",
     [("lower = 800.0\nupper = 1200.0", "lower = 1.0\nupper = 1200.0"),
      ("horizon_flights = 2.0e5 ", "horizon_flights = 2.0e6 ")],
     ["{file}:{line@path = \"life.trajectory.flights_per_interval\"}",
      "life.trajectory.flights_per_interval", "= 1 flights", "intervals; at most 1e+06 allowed"]),
    ("trajectory_kind_unknown", "b", "an unknown trajectory kind",
     [('kind = "progressive" ', 'kind = "random" ')],
     ["{file}:{line}", "life.trajectory.kind", '"random" is not allowed',
      '"progressive", "list", "markov"']),
    # --- [monte_carlo] -----------------------------------------------------------------------
    ("samples_zero", "u", "zero samples",
     [("samples = 20000 ", "samples = 0 ")],
     ["{file}:{line}", "monte_carlo.samples", "value 0", "allowed: [1, 1000000000000]"]),
    ("plan_unknown", "u", "an unknown sampling plan",
     [('plan = "lhs" ', 'plan = "random" ')],
     ["{file}:{line}", "monte_carlo.plan", '"random" is not allowed',
      '"monte_carlo", "lhs", "sobol"']),
    ("seed_negative", "u", "a negative seed",
     [("seed = 20261214", "seed = -1")],
     ["{file}:{line}", "monte_carlo.seed", "value -1", "allowed: [0, 9.2e+18]"]),
    ("particles_too_many", "u", "more erosion particles per sample than allowed",
     [("erosion_particles = 64 ", "erosion_particles = 100000 ")],
     ["{file}:{line}", "monte_carlo.erosion_particles", "value 100000", "allowed: [1, 65536]"]),
    ("stopping_target_without_cap", "u", "a stopping target without max_samples",
     [("target_rel_se_mean = 0.0 ", "target_rel_se_mean = 0.01 ")],
     ["{file}:", "monte_carlo.stopping.max_samples", "at least monte_carlo.samples = 20000"]),
    # --- [[uncertainty.parameter]] -----------------------------------------------------------
    ("dist_sd_zero", "u", "a truncated normal with sd = 0",
     [("mean = 5.5\nsd = 0.3", "mean = 5.5\nsd = 0.0")],
     ["{file}:", "uncertainty.parameter[3].dist", "truncated_normal", "sd must be > 0 (got 0)"]),
    ("dist_lower_not_below_upper", "u", "a uniform with lower >= upper",
     [("lower = 2.0\nupper = 4.0", "lower = 4.0\nupper = 2.0")],
     ["{file}:", "uncertainty.parameter[0].dist", "lower must be < upper",
      "lower = 4, upper = 2"]),
    ("dist_mode_outside_bounds", "u", "a triangular mode outside its bounds",
     [("mode = 1.5\nupper = 2.0", "mode = 2.5\nupper = 2.0")],
     ["{file}:", "uncertainty.parameter[2].dist", "mode must lie in [lower, upper] = [1.2, 2]",
      "got 2.5"]),
    ("dist_unknown", "u", "an unknown distribution",
     [('dist = "uniform"\nlower = 2.0', 'dist = "gaussian"\nlower = 2.0')],
     ["{file}:", "uncertainty.parameter[0].dist", "unknown distribution 'gaussian'",
      "fixed, normal, lognormal, uniform, triangular, truncated_normal, weibull"]),
    ("dist_unknown_parameter", "u", "a parameter the distribution does not take",
     [("lower = 800.0\nupper = 1200.0", "lower = 800.0\nupper = 1200.0\nmean = 1000.0")],
     ["{file}:{line@\\nmean = 1000.0}", "uncertainty.parameter[13].mean", "unknown parameter 'mean'",
      "allowed: lower, upper"]),
    ("dist_missing_parameter", "u", "a uniform without its upper bound",
     [("lower = 140.0\nupper = 190.0", "lower = 140.0")],
     ["{file}:", "uncertainty.parameter[11].dist", "missing parameter 'upper'"]),
    ("dist_gsd_not_above_one", "u", "a lognormal with gsd <= 1",
     [("median = 1.206\ngsd = 1.15", "median = 1.206\ngsd = 0.9")],
     ["{file}:", "uncertainty.parameter[5].dist", "gsd must be > 1 (got 0.9)"]),
    ("dist_truncation_without_mass", "u", "a truncated normal whose window carries no mass",
     [("mean = 6.5\nsd = 0.3\nlower = 5.9", "mean = 6.5\nsd = 0.003\nlower = 7.0")],
     ["{file}:", "uncertainty.parameter[4].dist", "carries no probability"]),
    ("dist_support_outside_range", "u", "an unbounded normal on a positive key",
     [('dist = "uniform"\nlower = 2.0\nupper = 4.0', 'dist = "normal"\nmean = 3.0\nsd = 0.5')],
     ["{file}:", "uncertainty.parameter.dist", "clamping.geometry.clearance_um",
      "support [-inf, inf]", "allows (> 0 µm)", "use a bounded distribution"]),
    ("dist_fixed_out_of_range", "u", "a fixed value outside the key's range",
     [('dist = "uniform"\nlower = 1.3\nupper = 1.8', 'dist = "fixed"\nvalue = 25.0')],
     ["{file}:", "erosion.particles.spread", "support [25, 25]", "(0, 20)"]),
    ("uncertain_path_unknown", "u", "an uncertain input on a key that does not exist",
     [('path = "clamping.geometry.clearance_um"', 'path = "clamping.geometry.clearence_um"')],
     ["{file}:{line}", "uncertainty.parameter.path", '"clamping.geometry.clearence_um"',
      'did you mean "clamping.geometry.clearance_um"']),
    ("uncertain_path_listed_twice", "u", "the same uncertain input listed twice",
     [('path = "erosion.particles.spread"', 'path = "erosion.particles.characteristic_diameter_um"')],
     ["{file}:{line}", "uncertainty.parameter[9].path",
      "'erosion.particles.characteristic_diameter_um' is listed twice"]),
    ("uncertain_parameter_string", "u", "a distribution parameter given as a string",
     [("lower = 0.36\nupper = 0.43", 'lower = 0.36\nupper = "0.43"')],
     ["{file}:{line@upper = \"0.43\"}", "uncertainty.parameter[6].upper", "expected a number", '"0.43"']),
    ("sampled_ka_below_km", "u", "an uncertain Km whose range reaches Ka = 40",
     [("# Clamping geometry: the paper's ranges.",
       '[[uncertainty.parameter]]\npath = "valve.torque_motor.Km"\ndist = "uniform"\n'
       "lower = 10.0\nupper = 45.0\n# Clamping geometry: the paper's ranges.")],
     ["{file}:{line@path = \"valve.torque_motor.Km\"}", "valve.torque_motor.Km", "= 45",
      "Ka = 40", "must exceed Km"]),
    ("sampled_eccentricity_above_clearance", "b",
     "an uncertain eccentricity that can reach the clearance",
     [("[pilot_gain]\n",
       '[[uncertainty.parameter]]\npath = "clamping.geometry.eccentricity_um"\n'
       'dist = "uniform"\nlower = 0.5\nupper = 3.5\n\n[pilot_gain]\n')],
     ["{file}:{line@path = \"clamping.geometry.eccentricity_um\"}",
      "clamping.geometry.eccentricity_um", "= 3.5", "clearance"]),
    # contamination.class is no uncertain input at all ("not an input that can be uncertain");
    # e0 is one, but inert while the gain comes from the curve.
    ("uncertain_input_inert", "b", "an uncertain input on a key the life model does not read",
     [("[pilot_gain]\n",
       '[[uncertainty.parameter]]\npath = "pilot_gain.eq32.e0_mm"\n'
       'dist = "uniform"\nlower = 0.13\nupper = 0.15\n\n[pilot_gain]\n')],
     ["{file}:{line@path = \"pilot_gain.eq32.e0_mm\"}", "uncertainty.parameter.path",
      '"pilot_gain.eq32.e0_mm"', "is not read by the life model", 'pilot_gain.model = "curve"',
      "[pilot_gain.curve]"]),
    ("sampled_extreme_underflows", "u", "a lognormal so wide that its sampled extremes are 0 or inf",
     [("median = 1.206\ngsd = 1.15", "median = 1.206\ngsd = 1.0e40")],
     ["{file}:", "clamping.materials.crushing_stress_GPa", "sampled values", "allows (> 0 GPa)"]),
    # --- missing and unknown keys, tables ----------------------------------------------------
    ("missing_required_key", "b", "a required key removed",
     [("Kt = 2.122      # N·m/A    torque coefficient (Eq. 1); spec 4, calibrated with Av so Av*xf = 2.73e-9 m³\n",
       None)],
     ["{file}:{line@[valve.torque_motor]}", "missing required key 'valve.torque_motor.Kt'",
      "[valve.torque_motor]"]),
    ("missing_required_table", "b", "the [demand] table removed",
     [("[demand]\ncurrent_mA = 60.0    # mA   step command (paper Fig. 3)\n"
       "pressure_MPa = 21.0  # MPa  demanded brake pressure at that command (paper Fig. 3)\n", None)],
     ["{file}", "missing required key 'demand'", "the top level"]),
    ("missing_mission_phases", "b", "a mission with no phase",
     [("# Mission profile", "[mission]\nphase = []\n# Mission profile")] +
     [(f"[[mission.phase]]\nname = \"{n}\"", f"[[mission_old.phase]]\nname = \"{n}\"") for n in
      ["differential braking while taxiing", "check before take-off",
       "brake before the take-off line", "take-off run", "flight", "landing brake",
       "taxi back to the apron", "ground check"]],
     ["{file}:", "mission.phase", "array of tables"]),
    ("unknown_key_typo", "b", "a misspelt key",
     [("clearance_um = 3.0 ", "clearence_um = 3.0 ")],
     ["{file}:{line}", "missing required key 'clamping.geometry.clearance_um'",
      "unknown key 'clearence_um'", "did you mean 'clearance_um'"]),
    ("unknown_key_monte_carlo", "u", "a misspelt [monte_carlo] key",
     [("samples = 20000 ", "samples = 20000\nsampels = 100 ")],
     ["{file}:{line@sampels}", "unknown key 'monte_carlo.sampels'", "did you mean 'samples'"]),
    ("unknown_table", "b", "a table no reader knows",
     [("[demand]\n", "[valve.servo]\ngain = 1.0\n\n[demand]\n")],
     ["{file}:", "unknown key 'valve.servo'"]),
    ("unknown_top_level_key", "b", "an unknown key at the top level",
     [("[valve.torque_motor]\n", "version = 2\n\n[valve.torque_motor]\n")],
     ["{file}:{line}", "unknown key 'version'"]),
    # --- the reading mechanism (issue 25) -----------------------------------------------------
    ("integer_beyond_int", "b", "an integer key beyond its type (2^32 + 1 once wrapped to 1)",
     [("max_class = 8 ", "max_class = 8\nreset_every_intervals = 4294967297 ")],
     ["{file}:{line@reset_every}", "life.trajectory.reset_every_intervals", "value 4294967297",
      "allowed: [0, 2147483647]"]),
    ("integer_beyond_int64", "u", "an integer beyond 64 bits",
     [("samples = 20000 ", "samples = 92233720368547758070 ")],
     ["{file}:{line}", "TOML syntax error"]),
    ("quoted_dotted_key", "b", "a quoted dotted key aliasing a real key's path",
     [("[valve.torque_motor]\n", '[valve]\n"jet_amplifier.kp" = 1.0\n\n[valve.torque_motor]\n')],
     ["{file}:{line@\"jet}", 'key "jet_amplifier.kp" in [valve]', "only ASCII letters"]),
    ("quoted_index_key", "b", "a quoted key that looks like an array element",
     [("duration_min = 5.0\ncommanded = true", 'duration_min = 5.0\n"commanded[0]" = true')],
     ["{file}:{line@\"commanded}", 'key "commanded[0]" in [mission.phase[0]]']),
    ("misspelt_short_required_key", "b", "a short required key misspelt (Kh as Khx)",
     [("Kh = 2.0e5 ", "Khx = 2.0e5 ")],
     ["{file}:{line@[valve.spool]}", "missing required key 'valve.spool.Kh'",
      "found unknown key 'Khx' at ", "{file}:{line}: did you mean 'Kh'?"]),
    ("misspelt_key_case", "b", "a required key in the wrong case",
     [("Ja = 4.0e-7 ", "JA = 4.0e-7 ")],
     ["missing required key 'valve.torque_motor.Ja'",
      "found unknown key 'JA' at ", "{file}:{line}: did you mean 'Ja'?"]),
    ("nest_dotted_key_40", "b", "a dotted key 40 levels deep",
     [("[demand]\n", "[demand]\n" + ".".join(["a"] * 40) + " = 1\n")],
     ["{file}:{line@a.a}", "nested 33 deep here; at most 32 levels allowed"]),
    ("nest_table_header_40", "b", "a table header 40 levels deep",
     [("[demand]\n", "[" + ".".join(["a"] * 40) + "]\n\n[demand]\n")],
     ["{file}:{line}", "at most 32 levels allowed"]),
    ("nest_arrays_40", "b", "arrays nested 40 deep",
     [("Ff2 = 1.0 ", "Ff2 = " + "[" * 40 + "1.0" + "]" * 40 + " ")],
     ["{file}:{line}", "at most 32 levels allowed"]),
    ("nest_inline_tables_40", "b", "inline tables nested 40 deep",
     [("Ff2 = 1.0 ", "Ff2 = " + "{ a = " * 40 + "1" + " }" * 40 + " ")],
     ["{file}:{line}", "at most 32 levels allowed"]),
    ("invalid_utf8_in_string", "b", "invalid UTF-8 inside a string value",
     [('standard = "GJB420B"', 'standard = "GJB\udcff420B"')],
     ["{file}:{line}", "TOML syntax error"]),
    ("control_chars_in_value", "b", "a string value with escaped control characters",
     [('standard = "GJB420B"', 'standard = "GJB\\u0007\\n420B"')],
     ["{file}:{line}", "contamination.standard", '"GJB\\x07\\n420B"']),
    # --- syntax ------------------------------------------------------------------------------
    ("syntax_unclosed_table", "b", "an unclosed table header",
     [("[valve.jet_amplifier]\n", "[valve.jet_amplifier\n")],
     ["{file}:{line}", "TOML syntax error"]),
    ("syntax_missing_value", "b", "a key without a value",
     [("Ff2 = 1.0 ", "Ff2 = ")],
     ["{file}:{line}", "TOML syntax error"]),
    ("syntax_unterminated_string", "b", "an unterminated string",
     [('standard = "GJB420B"', 'standard = "GJB420B')],
     ["{file}:{line}", "TOML syntax error"]),
    ("duplicate_key", "b", "a key given twice",
     [("Km = 15.0 ", "Km = 15.0\nKm = 16.0 ")],
     ["{file}:", "TOML syntax error", "Km"]),
    ("duplicate_table", "b", "a table given twice",
     [("[demand]\n", "[valve.jet_amplifier]\nkp = 6.0e10\n\n[demand]\n")],
     ["{file}:", "TOML syntax error", "valve.jet_amplifier"]),
]

RAW = [
    ("empty_file", "an empty file", b"", ["{file}", "missing required key 'valve'"]),
    ("only_comments", "a file with nothing but comments",
     b"# servolife config\n# (nothing here)\n", ["{file}", "missing required key 'valve'"]),
    ("binary_garbage", "binary garbage (invalid UTF-8 and control bytes)",
     bytes([0x00, 0xFF, 0xFE, 0x13, 0x37, 0x80, 0x81, 0x0A, 0xC3, 0x28, 0x00, 0x7F]),
     ["{file}:1", "TOML syntax error"]),
]


def header(name, base, description, expects):
    lines = [f"# Bad config: {description}.",
             f"# Derived from {base} with one defect (tests/configs/bad/generate.py)."]
    lines += [f"# expect: {e}" for e in expects]
    return "\n".join(lines) + "\n"


def write_case(name, base_key, description, edits, expects):
    base = BASE[base_key]
    text = (ROOT / base).read_text()
    anchor = None
    for old, new in edits:
        pos = text.find(old)
        if pos < 0:
            raise SystemExit(f"{name}: '{old[:40]}' not in {base}")
        text = text[:pos] + (new or "") + text[pos + len(old):]
        if anchor is None:
            anchor = pos
    fname = f"{name}.toml"
    pre = header(name, base, description, expects)
    line = pre.count("\n") + text[:anchor].count("\n") + 1
    def line_of(match):  # {line@TEXT}: the line of TEXT in the written file (after the header)
        anchor_text = match.group(1).replace("\\n", "\n")  # a leading \n: at a line start
        at = text.index(anchor_text) + (1 if anchor_text.startswith("\n") else 0)
        return str(pre.count("\n") + text[:at].count("\n") + 1)

    expects = [re.sub(r"\{line@([^}]*)\}", line_of, e) for e in expects]
    expects = [e.replace("{line}", str(line)).replace("{file}", fname) for e in expects]
    # surrogateescape: a \udcXX in a case is the raw byte 0xXX (invalid UTF-8 on purpose)
    (OUT / fname).write_bytes((header(name, base, description, expects) + text)
                              .encode("utf-8", "surrogateescape"))


def main():
    for old in OUT.glob("*.toml"):
        old.unlink()
    for case in CASES:
        write_case(*case)
    for name, description, data, expects in RAW:
        # Raw cases carry their expectations in a sidecar, as the file itself must stay raw.
        fname = f"{name}.toml"
        (OUT / fname).write_bytes(data)
        exp = [e.replace("{file}", fname) for e in expects]
        (OUT / f"{name}.expect").write_text(
            f"# Bad config: {description}.\n" + "".join(f"# expect: {e}\n" for e in exp))
    print(f"{len(CASES) + len(RAW)} cases in {OUT}")


if __name__ == "__main__":
    main()
