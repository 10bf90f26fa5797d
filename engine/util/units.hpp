#pragma once
// Unit factors used at the config boundary: a value in the unit a key's name carries, times
// its factor, is SI (e.g. clearance_um * kUm is metres).
#include <numbers>

namespace servolife::units {

inline constexpr double kUm = 1e-6;                       // µm -> m
inline constexpr double kMm = 1e-3;                       // mm -> m
inline constexpr double kMPa = 1e6;                       // MPa -> Pa
inline constexpr double kGPa = 1e9;                       // GPa -> Pa
inline constexpr double kLitrePerMin = 1e-3 / 60.0;       // L/min -> m³/s
inline constexpr double kDeg = std::numbers::pi / 180.0;  // deg -> rad

}  // namespace servolife::units
