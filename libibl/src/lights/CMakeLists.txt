# Lights from probes: the extraction methods, light sets and their JSON, irradiance, rigs, previews.
ibl_stage(lights
  DEPENDS probe
  PUBLIC_HEADERS light_extraction.hpp light_set.hpp irradiance.hpp light_rig.hpp light_preview.hpp
  SOURCES
    brightest_pixels.cpp
    irradiance.cpp
    light_extraction.cpp
    light_preview.cpp
    light_rig.cpp
    light_set.cpp
    light_set_json.cpp
    lloyd_relaxation.cpp
    median_cut.cpp
    latlong_grid.hpp
    light_methods.hpp
    nearest_site.hpp
    radiance_moments.hpp
  LINKS nlohmann_json::nlohmann_json)
