# Tone mapping: the operators on the CPU and their GLSL pass.
ibl_stage(tonemap
  DEPENDS gl
  PUBLIC_HEADERS tone_mapping.hpp gpu_tone_mapper.hpp
  SOURCES
    gpu_tone_mapper.cpp
    tone_mapping.cpp
    tonemap_local.cpp
    tone_curves.hpp
    tone_parameters.hpp
    tonemap_local.hpp
  LINKS PkgConfig::epoxy)
