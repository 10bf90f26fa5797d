// Fixture: a model reading the engine's config (line 3).
#pragma once
#include "engine/config/config.hpp"
