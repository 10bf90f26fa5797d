# engine/studies/: Studies over many runs: Sobol indices, sweeps, elasticities, requirement inversion, and
# their output documents.
target_sources(servolife_engine PRIVATE
  elasticity.cpp
  elasticity.hpp
  requirement.cpp
  requirement.hpp
  sobol.cpp
  sobol.hpp
  study_output.cpp
  study_output.hpp
  sweep.cpp
  sweep.hpp)
