// Fixture of tests/layering/check_wrong_tree.cmake: stats/ may include the shared vocabulary
// header models/failure_mode.hpp (line 3), no other models/ header (line 4).
#include "models/failure_mode.hpp"
#include "models/life.hpp"
