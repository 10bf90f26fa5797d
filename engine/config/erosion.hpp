#pragma once
// The [erosion] section (reduced-order boss erosion, paper Sec. 5.1, Eq. 29) and the
// [pilot_gain] section (geometry -> pressure gain, Eqs. 30-32 or a calibrated curve).
#include "models/erosion.hpp"
#include "models/pilot_gain.hpp"

namespace servolife {

class TableReader;

// Reads [erosion], [erosion.jet], [erosion.geometry] and [erosion.particles]; converts to SI
// (keys in mm, µm, MPa, deg carry the unit in their name); checks ranges and the relations
// within the section (a Table 1 that starts at 0 deg and ends at 90 deg, a count reference
// size that is a GJB420B size). Derived keys left out are NaN until resolve_derived.
ErosionParams read_erosion(const TableReader& t);

// Reads [pilot_gain] (model = "eq32" | "curve"), [pilot_gain.eq32] and [pilot_gain.curve]
// (each optional unless selected; read and checked when present). Checks that the curve is
// monotone (Le from 0 strictly increasing, kp strictly decreasing); that Eq. 32 decreases from
// e0 on is a row of engine/config/model_conditions.cpp.
PilotGainModel read_pilot_gain(const TableReader& t);

}  // namespace servolife
