// Fixture: CLI11 outside engine/cli/ (line 4).
#pragma once

#include <CLI/CLI.hpp>
