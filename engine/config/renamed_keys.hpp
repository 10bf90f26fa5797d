#pragma once
// Config keys renamed so their names say what they are: an old name is an error naming the
// new one (never an unknown key without a hint, never silently ignored).
#include <string_view>
#include <vector>

namespace servolife {

struct RenamedKey {
  std::string_view old_path;  // full dotted path
  std::string_view new_path;
  std::string_view why;
};

inline const std::vector<RenamedKey>& renamed_keys() {
  static const std::vector<RenamedKey> kRenamed = {
      {"erosion.particles.mean_diameter_um", "erosion.particles.characteristic_diameter_um",
       "the Rosin-Rammler characteristic size, where the mass fraction above is 1/e, not a mean"},
  };
  return kRenamed;
}

}  // namespace servolife
