# The built-in demo: the cloister's geometry and its procedural textures.
ibl_stage(demo
  DEPENDS scene
  PUBLIC_HEADERS demo_scene.hpp
  SOURCES
    demo_geometry.cpp
    demo_scene.cpp
    procedural_textures.cpp
    demo_geometry.hpp
    procedural_textures.hpp)
