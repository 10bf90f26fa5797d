# engine/deterministic/: The model at the config's point values, without sampling: curves and point results of
# the dynamics commands (life, step, threshold, curves, sensitivity), ModelError guard.
target_sources(servolife_engine PRIVATE
  command_inputs.cpp
  command_inputs.hpp
  figures.cpp
  figures.hpp
  model_guard.cpp
  model_guard.hpp)
