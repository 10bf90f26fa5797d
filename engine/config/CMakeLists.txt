# engine/config/: The config: the section readers, overrides, cross-field validation,
# uncertain inputs, derived values, model set-up.
target_sources(servolife_engine PRIVATE
  clamping.cpp
  clamping.hpp
  config.cpp
  config.hpp
  derived_params.cpp
  derived_params.hpp
  erosion.cpp
  erosion.hpp
  life.cpp
  life.hpp
  model_conditions.cpp
  model_conditions.hpp
  model_setup.cpp
  model_setup.hpp
  monte_carlo.cpp
  monte_carlo.hpp
  override.cpp
  override.hpp
  renamed_keys.hpp
  uncertain_inputs.cpp
  uncertain_inputs.hpp
  valve.cpp)
