#pragma once
// Rosin-Rammler particle-size distribution (paper Eqs. 27-28), used for erosion particles.
// Y(d) = exp(-(d/dbar)^n) is the MASS fraction of particles larger than d.
// Sizes in metres.

namespace servolife {

struct RosinRammler {
  // dbar: the characteristic size, at which Y = e^-1 (not a mean; the config key is
  // erosion.particles.characteristic_diameter_um) [m] (paper: 44 µm)
  double characteristic_diameter;
  double spread;  // n [-] (paper: 1.52)
};

// Eq. 27: mass fraction of particles larger than d.
double mass_fraction_larger(const RosinRammler& rr, double d);

// Mass-weighted quantile: the size below which a mass fraction u lies (u in [0, 1)).
double mass_quantile(const RosinRammler& rr, double u);

// Mass-weighted probability density [1/m].
double mass_density(const RosinRammler& rr, double d);

// Number weighting. The number density is the mass density divided by d^3 (renormalised);
// for n < 3 it is not normalisable near d = 0, so it needs a lower size cut-off d_min > 0.
// Number fraction of particles (of size >= d_min) larger than d.
double number_fraction_larger(const RosinRammler& rr, double d, double d_min);

// Number-weighted probability density on [d_min, inf) [1/m] (0 below d_min).
double number_density(const RosinRammler& rr, double d, double d_min);

// Number-weighted quantile on [d_min, inf) (bracketing root finder, TOMS 748).
double number_quantile(const RosinRammler& rr, double u, double d_min);

// Mean particle mass per unit particle density of the number-weighted distribution on
// [d_min, inf): E[pi d^3 / 6] [m^3]; multiply by the particle density for kg.
double number_mean_volume(const RosinRammler& rr, double d_min);

// Non-normalised upper incomplete gamma Gamma(a, x) for any real a (x > 0; x >= 0 if a > 0).
// Boost's tgamma(a, x) needs a > 0; below that this applies the downward recurrence
// Gamma(a, x) = (Gamma(a+1, x) - x^a e^-x) / a from Gamma(a+k, x) (or E1(x) = Gamma(0, x)).
// Used by the number weighting: a = 1 - 3/n is negative for n < 3.
double upper_incomplete_gamma(double a, double x);

}  // namespace servolife
