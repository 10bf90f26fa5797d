#pragma once
// Oil cleanliness classes and their particle counts: GJB420B (the paper's Table 2), SAE AS4059
// cumulative classes, NAS 1638 and ISO 4406:1999.
//
// Size bases. GJB420B/AS4059 columns are sizes A-F: >1, >5, >15, >25, >50, >100 µm on the
// ISO 4402 (ACFTD) calibration / optical microscope basis, which AS4059 itself lists as
// equivalent to >4, >6, >14, >21, >38, >70 µm(c) on the ISO 11171 basis. NAS 1638 bins are
// on the ISO 4402 / microscope basis. ISO 4406 counts particles >= 4, 6, 14 µm(c) (ISO 11171).
// The paper (and the models) use ISO 4402 sizes, so every count curve below is expressed on
// that basis; ISO 4406 numbers are placed at 1, 5, 15 µm through AS4059's correspondence.
//
// What is a printed table, what is derived and what is approximate is said at each function.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace servolife {

// ---------------------------------------------------------------------------------------
// GJB420B = SAE AS4059 cumulative classes (AS4059 Table 2).

// Size thresholds of the GJB420B table (AS4059 size codes A-F, ISO 4402 basis) [m].
inline constexpr std::array<double, 6> kGjbSizes = {1e-6, 5e-6, 15e-6, 25e-6, 50e-6, 100e-6};
// The same columns on the ISO 11171 basis, µm(c) [m] (AS4059's own correspondence).
inline constexpr std::array<double, 6> kAs4059SizesIso11171 = {4e-6,  6e-6,  14e-6,
                                                               21e-6, 38e-6, 70e-6};
inline constexpr std::array<char, 6> kAs4059SizeCodes = {'A', 'B', 'C', 'D', 'E', 'F'};

// A GJB420B / AS4059 class: an integer code where 000 -> -2, 00 -> -1, 0 -> 0, 1..12 as printed.
struct GjbClass {
  int code;
  std::string name() const;  // "000", "00", "0", "1", ..., "12"
};

// Smallest and largest supported codes.
inline constexpr int kGjbMinCode = -2;
inline constexpr int kGjbMaxCode = 12;

// Cumulative count per 100 mL above each of kGjbSizes. Classes 000, 00, 0 and 1-10 are the
// printed AS4059 Table 2 rows (1-10 = the paper's Table 2). Classes 11 and 12 are derived by
// the standard's factor-2 progression from class 10 (rows not verified against a printed
// copy, so not stored as printed): 11 = 2 x class 10, 12 = 4 x class 10.
std::array<double, 6> gjb420b_counts_per_100mL(GjbClass c);

// Parse "000", "00", "0", ..., "12"; nullopt if not a class of the standard.
std::optional<GjbClass> parse_gjb_class(std::string_view text);

// AS4059 size code 'A'..'F' (either case) -> column index 0..5.
std::optional<std::size_t> as4059_size_index(char code);

// The AS4059 class of a measured cumulative count in one column: the smallest class whose
// limit is >= the count; nullopt above class 12.
std::optional<GjbClass> as4059_class_for_count(std::size_t size_index, double count_per_100mL);

// ---------------------------------------------------------------------------------------
// NAS 1638: differential counts per 100 mL (printed table, classes 00-12).

struct NasClass {
  int code;  // 00 -> -1, 0..12 as printed
  std::string name() const;
};
inline constexpr int kNasMinCode = -1;
inline constexpr int kNasMaxCode = 12;

// Lower edges of the bins 5-15, 15-25, 25-50, 50-100, >100 µm (ISO 4402 basis) [m].
inline constexpr std::array<double, 5> kNasBinLower = {5e-6, 15e-6, 25e-6, 50e-6, 100e-6};

std::array<double, 5> nas1638_counts_per_100mL(NasClass c);  // printed differential counts
// Cumulative N(>5), N(>15), N(>25), N(>50), N(>100 µm) per 100 mL: sums of the bins.
std::array<double, 5> nas1638_cumulative_per_100mL(NasClass c);
std::optional<NasClass> parse_nas_class(std::string_view text);  // "00", "0", ..., "12"

// The NAS class of measured differential counts: the highest class any bin requires (the usual
// reporting convention; NAS 1638 states none). nullopt above class 12.
std::optional<NasClass> nas1638_class_for_counts(const std::array<double, 5>& counts_per_100mL);

// ---------------------------------------------------------------------------------------
// ISO 4406:1999 scale numbers (printed Table 1): particles per mL, more than / up to and
// including. The printed boundaries are 0.01 * 2^R rounded (1.3, 2.5, 640, 1300, ...).

inline constexpr std::array<double, 3> kIso4406Sizes = {4e-6, 6e-6, 14e-6};  // µm(c) [m]
inline constexpr int kIso4406MaxScale = 28;

struct Iso4406Range {
  double more_than, up_to;  // per mL
};
Iso4406Range iso4406_range(int scale_number);  // 0..28
// The scale number whose range holds a count per mL; nullopt above 2,500,000 (">28").
std::optional<int> iso4406_scale_number(double count_per_mL);

// A code "R4/R6/R14"; ge4 absent for the two-number form "-/R6/R14" (microscope counts).
struct Iso4406Code {
  std::optional<int> ge4;
  int ge6;
  int ge14;
  std::string str() const;  // "18/16/13" or "-/16/13"
};
// Parses "18/16/13" and "-/16/13". nullopt for anything else: wrong number of fields,
// non-digits, scale numbers outside 0..28, or numbers increasing with size (cumulative counts
// cannot grow with size).
std::optional<Iso4406Code> parse_iso4406(std::string_view text);

// ---------------------------------------------------------------------------------------
// Conversions.

// AS4059/GJB420B class -> ISO 4406: the scale numbers of the class limits at A, B, C (4, 6,
// 14 µm(c)), per 100 mL / 100. Approximate in meaning: a class is a limit, a code a range.
Iso4406Code as4059_to_iso4406(GjbClass c);
// ISO 4406 scale number at AS4059 column size_index (0 = A / 4 µm(c), 1 = B, 2 = C) -> the
// smallest AS4059 class whose limit covers the upper end of the ISO range (conservative).
std::optional<GjbClass> iso4406_to_as4059(int scale_number, std::size_t size_index);
// NAS 1638 -> ISO 4406, approximate: the cumulative sums N(>5 µm), N(>15 µm) are scored at
// 6 and 14 µm(c) (AS4059's correspondence). NAS has no size below 5 µm: the 4 µm(c) number is
// left out ("-/R6/R14").
Iso4406Code nas1638_to_iso4406(NasClass c);

// ---------------------------------------------------------------------------------------
// A class in any supported standard, and its particle counts per m^3.

struct As4059Class {
  int code;  // as GjbClass: 000 -> -2, 00 -> -1, 0..12
};
using CleanlinessClass = std::variant<GjbClass, As4059Class, NasClass, Iso4406Code>;

// standard: "GJB420B", "AS4059", "NAS1638", "ISO4406" (case and ' ', '-', '_' ignored, so
// "SAE AS4059", "NAS 1638", "ISO-4406" work). nullopt for an unknown standard or class text.
std::optional<CleanlinessClass> parse_cleanliness(std::string_view standard, std::string_view text);
std::string describe(const CleanlinessClass& c);  // "GJB420B class 7", "ISO 4406 18/16/13"

// Table points (size [m], particles per m^3 larger than size), sizes ascending, ISO 4402 basis:
//   GJB420B/AS4059: the six columns.
//   NAS 1638: 1 µm from the AS4059 class of the same number (NAS has no size below 5 µm; the
//     AS4059 B-F columns equal the NAS cumulative sums to 3 significant figures), then the
//     NAS cumulative sums at 5, 15, 25, 50, 100 µm.
//   ISO 4406: the upper ends of the ranges at 1, 5, 15 µm (= 4, 6, 14 µm(c)). Without a 4 µm(c)
//     number, the 1 µm point is N(>5 µm) x 100000/38900 (the A/B ratio of AS4059 class 7).
std::vector<std::pair<double, double>> cumulative_count_points(const CleanlinessClass& c);

// Cumulative count above d through table points, interpolated linearly in (ln d, ln N) between
// them; APPROXIMATE between table sizes (the standards define only the table sizes) and an
// EXTRAPOLATION outside them (end segment's slope). A segment ending at a printed 0 is
// interpolated linearly in (d, N) and is 0 beyond.
double interpolate_cumulative(std::span<const std::pair<double, double>> points, double d);

// Particles per m^3 larger than d [m] (ISO 4402 basis), and between d1 < d2. Each call builds
// the table points; per-sample code should keep cumulative_count_points() and call
// interpolate_cumulative().
double particles_per_m3_above(const CleanlinessClass& c, double d);
double particles_per_m3_between(const CleanlinessClass& c, double d1, double d2);

}  // namespace servolife
