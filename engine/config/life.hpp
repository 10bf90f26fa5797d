#pragma once
// Reading of [contamination], [mission] and [life] (trajectory, failure limits).
#include <string>
#include <vector>

#include "models/mission.hpp"
#include "models/trajectory.hpp"

namespace servolife {

class TableReader;

struct ContaminationSettings {
  int class_code;  // GJB420B / AS4059 cumulative class (000 -> -2, 00 -> -1)
};

struct LifeSettings {
  std::vector<int> report_classes;  // classes tabulated by `servolife life`
  double max_friction;              // Fmax: spool sticks when Ff1 exceeds it [N] (Eq. 54)
  double wear_density;              // rho of Eq. 50: eroded mass -> wear depth [kg/m³]
  TrajectoryParams trajectory;
};

ContaminationSettings read_contamination(const TableReader& t);
MissionProfile read_mission(const TableReader& t);
LifeSettings read_life(const TableReader& t);

// A cleanliness class value: an integer 0-12 or a string "000", "00", "0"-"12".
int read_class(const TableReader& t, std::string_view key);
std::string class_name(int code);

// Bound on horizon_flights / flights_per_interval: the life walk visits the intervals one by
// one, so this bounds a sample's cost (a valve that never wears would walk all of them).
inline constexpr double kMaxIntervals = 1e6;

// Human-readable trajectory ("class 2, +1 per 1000 flights up to class 8").
std::string describe_trajectory(const TrajectoryParams& t);

}  // namespace servolife
