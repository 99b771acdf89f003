# Debian's OpenImageIOConfig.cmake names /usr/include/opencv4 even without OpenCV installed, which
# CMake refuses; its pkg-config file has no such defect.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(glm REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Threads REQUIRED)

add_library(ibl SHARED)
# Probes, statistics, light extraction and light rigs (issue 2).
target_sources(ibl PRIVATE
  src/error.cpp
  src/log.cpp
  src/parallel.cpp
  src/image.cpp
  src/image_io.cpp
  src/probe_layout.cpp
  src/probe_mapping.cpp
  src/probe.cpp
  src/probe_resample.cpp
  src/probe_stats.cpp
  src/spherical_harmonics.cpp
  src/irradiance.cpp
  src/light_set.cpp
  src/light_set_json.cpp
  src/brightest_pixels.cpp
  src/median_cut.cpp
  src/lloyd_relaxation.cpp
  src/light_extraction.cpp
  src/light_rig.cpp
  src/light_preview.cpp
  src/file_hash.cpp
)
# Tone mapping (issue 4).
target_sources(ibl PRIVATE
)
# Scene import (issue 3).
target_sources(ibl PRIVATE
  src/camera.cpp
)
# The built-in demo: procedural sky probe and cloister scene (issue 3).
target_sources(ibl PRIVATE
)
# OpenGL: headless context, renderer, shaders (issue 3).
target_sources(ibl PRIVATE
)
add_library(ibl::ibl ALIAS ibl)
set_target_properties(ibl PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  DEFINE_SYMBOL IBL_BUILDING_LIBRARY)
target_include_directories(ibl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ibl PUBLIC cxx_std_20)
target_compile_options(ibl PRIVATE -Wall -Wextra -Wpedantic)
# glm is part of the public API (directions and colours are glm vectors).
target_link_libraries(ibl
  PUBLIC glm::glm
  PRIVATE PkgConfig::OpenImageIO nlohmann_json::nlohmann_json OpenSSL::Crypto Threads::Threads)

install(TARGETS ibl EXPORT iblTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ibl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT iblTargets NAMESPACE ibl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ibl)

include(CMakePackageConfigHelpers)
configure_package_config_file(iblConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/iblConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ibl)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/iblConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/iblConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/iblConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ibl)
