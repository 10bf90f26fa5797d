# engine/toml/: reading TOML safely and strictly: size, depth and quoting limits, typed reads
# with units and physical ranges, unknown keys, the record of which keys the life model reads.
target_sources(servolife_engine PRIVATE
  limits.cpp
  limits.hpp
  reader.cpp
  reader.hpp)
