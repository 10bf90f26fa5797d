#pragma once
// The [clamping] section: spool-clamping model (paper Sec. 5.2, Eqs. 33-48) and the
// modified-lognormal size distribution of the clamping particles (Eq. 44).
#include "distributions/modified_lognormal.hpp"
#include "models/clamping_params.hpp"

namespace servolife {

class TableReader;

struct ClampingConfig {
  ClampingParams params{};
  ModifiedLognormal particles{0.39};  // B of Eq. 44 and d_ref = 1 µm
  bool B_fitted = false;              // true when B was fitted to GJB420B Table 2 (fit_B = true)
};

// Reads [clamping], [clamping.geometry], [clamping.materials], [clamping.flow],
// [clamping.filter_cake] and [clamping.particles]; converts to SI; checks ranges (e1 < h and
// s < 1 are rows of engine/config/model_conditions.hpp). Derived keys left out are NaN.
ClampingConfig read_clamping(const TableReader& t);

}  // namespace servolife
