# Light probes: layouts, mappings, loading, resampling, statistics, and the built-in sky and sun.
ibl_stage(probe
  DEPENDS core
  PUBLIC_HEADERS probe.hpp probe_layout.hpp probe_mapping.hpp probe_stats.hpp sky.hpp
  SOURCES
    probe.cpp
    probe_layout.cpp
    probe_mapping.cpp
    probe_resample.cpp
    probe_stats.cpp
    sky_model.cpp
    solar_position.cpp
    rotation.hpp)
