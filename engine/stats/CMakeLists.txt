# engine/stats/: Life statistics: accumulator, quantile sketch, run statistics, Kaplan-Meier, life fits
# and their bounds. Knows nothing of valves.
target_sources(servolife_engine PRIVATE
  accumulator.cpp
  accumulator.hpp
  kaplan_meier.cpp
  kaplan_meier.hpp
  life_fit.cpp
  life_fit.hpp
  life_fit_bounds.cpp
  life_fit_detail.hpp
  quantile_sketch.cpp
  quantile_sketch.hpp
  life_statistics.cpp
  life_statistics.hpp)
