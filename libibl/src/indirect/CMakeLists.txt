# Indirect light: the scene's interreflection under a light rig, baked at the vertices of a refined
# copy of its meshes for the renderer to add (first paper's renders lacked it).
ibl_stage(indirect
  DEPENDS radiosity lights scene
  PUBLIC_HEADERS indirect_light.hpp
  SOURCES
    indirect_bake.cpp
    mesh_refinement.cpp
    mesh_refinement.hpp
  LINKS Threads::Threads)
