# Rendering: the Blinn-Phong renderer, its shadow maps, and the render job every front end calls.
ibl_stage(render
  DEPENDS lights indirect gl demo tonemap
  PUBLIC_HEADERS renderer.hpp render_job.hpp
  SOURCES
    render_job.cpp
    render_job_json.cpp
    renderer.cpp
    light_groups.cpp
    light_groups.hpp
    shader_variants.cpp
    shader_variants.hpp
    glossy_environment.cpp
    glossy_environment.hpp
    shading_buffers.cpp
    shading_buffers.hpp
    shadow_plan.cpp
    shadow_plan.hpp
    visibility_cache.cpp
    visibility_cache.hpp
  LINKS PkgConfig::epoxy nlohmann_json::nlohmann_json)
