// Fixture of tests/layering/check_wrong_tree.cmake: mc/ reaching into run/ (line 3).
#include "engine/mc/pipeline.hpp"
#include "engine/run/life_evaluator.hpp"
