# Windows: the GLFW viewer, the calibration viewer and the orbit camera.
ibl_stage(viewers
  DEPENDS render composite
  PUBLIC_HEADERS viewer.hpp calibration_viewer.hpp orbit_camera.hpp
  SOURCES
    calibration_viewer.cpp
    glfw_window.cpp
    orbit_camera.cpp
    viewer.cpp
    glfw_window.hpp
  LINKS PkgConfig::glfw3 PkgConfig::epoxy nlohmann_json::nlohmann_json)
