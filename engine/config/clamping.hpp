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
// [clamping.filter_cake] and [clamping.particles]; converts to SI; checks ranges and the
// within-section relations (e1 < h, crushing strain s < 1). Derived keys left out are NaN.
ClampingConfig read_clamping(const TableReader& t);

// The relations that need the derived Dv and Δp (validate, after resolve_derived): ε <= 1 and
// a positive cake deposition flow. `t` is [clamping].
void validate_clamping(const ClampingParams& p, const TableReader& t);

}  // namespace servolife
