# Radiosity: patches, form factors, visibility, the distant hemisphere and the solver (second paper).
ibl_stage(radiosity
  DEPENDS probe
  PUBLIC_HEADERS radiosity.hpp
  SOURCES
    distant_hemisphere.cpp
    element_refinement.cpp
    form_factors.cpp
    patch_mesh.cpp
    radiosity_model.cpp
    hierarchical_solver.cpp
    progressive_solver.cpp
    radiosity_solve.cpp
    ray_caster.cpp
    element_refinement.hpp
    form_factors.hpp
    patch_mesh.hpp
    radiosity_model.hpp
    radiosity_solve.hpp
    ray_caster.hpp
  LINKS Threads::Threads)
