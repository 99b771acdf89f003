# Rendering: the Blinn-Phong renderer, its shadow maps, and the render job every front end calls.
ibl_stage(render
  DEPENDS lights gl demo tonemap
  PUBLIC_HEADERS renderer.hpp
  SOURCES
    renderer.cpp
    shadow_plan.cpp
    shadow_plan.hpp
  LINKS PkgConfig::epoxy)
