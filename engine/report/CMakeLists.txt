# engine/report/: The HTML/Markdown report and its SVG figures and tables, from a run's documents.
target_sources(servolife_engine PRIVATE
  charts.cpp
  charts.hpp
  html.cpp
  html.hpp
  inputs.cpp
  inputs.hpp
  markdown.cpp
  markdown.hpp
  samples.cpp
  samples.hpp
  studies.cpp
  studies.hpp
  svg_axis.cpp
  svg_axis.hpp
  svg_plot.cpp
  svg_plot.hpp
  tables.cpp
  tables.hpp)
