# engine/run/: One Monte-Carlo run of the life model: the per-sample life evaluator, the analytic test
# models, run set-up, summary document, samples.csv, run directories.
target_sources(servolife_engine PRIVATE
  analytic_models.cpp
  analytic_models.hpp
  life_evaluator.cpp
  life_evaluator.hpp
  run_dir.cpp
  run_dir.hpp
  run_setup.cpp
  run_setup.hpp
  samples_csv.cpp
  samples_csv.hpp
  summary.cpp
  summary.hpp)
