# Compositing into photographs (second paper): the job, calibration, object shading, the compositor.
ibl_stage(composite
  DEPENDS lights radiosity scene
  PUBLIC_HEADERS composite_job.hpp compositor.hpp camera_calibration.hpp
  SOURCES
    blinn_phong.hpp
    camera_calibration.cpp
    composite_job.cpp
    compositor.cpp
    pixel_camera.cpp
    pixel_camera.hpp
  LINKS PkgConfig::OpenImageIO nlohmann_json::nlohmann_json)
