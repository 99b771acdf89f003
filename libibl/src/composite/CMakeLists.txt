# Compositing into photographs (second paper): the job, the pinhole camera and its calibration, the
# radiosity scene and its solves, the floor fit, object shading, the compositor.
ibl_stage(composite
  DEPENDS lights radiosity scene
  PUBLIC_HEADERS composite_job.hpp compositor.hpp camera_calibration.hpp
  SOURCES
    camera_calibration.cpp
    composite_job.cpp
    composite_scene.cpp
    composite_solve.cpp
    compositor.cpp
    floor_fit.cpp
    object_shading.cpp
    pixel_camera.cpp
    blinn_phong.hpp
    composite_scene.hpp
    composite_solve.hpp
    floor_fit.hpp
    job_error.hpp
    object_shading.hpp
    pixel_camera.hpp
  LINKS PkgConfig::OpenImageIO nlohmann_json::nlohmann_json)
