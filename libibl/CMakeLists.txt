# Debian's OpenImageIOConfig.cmake names /usr/include/opencv4 even without OpenCV installed, which
# CMake refuses; its pkg-config file has no such defect.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(assimp REQUIRED IMPORTED_TARGET assimp)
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
  src/tone_mapping.cpp
  src/tonemap_local.cpp
)
# Scene import (issue 3).
target_sources(ibl PRIVATE
  src/camera.cpp
  src/scene.cpp
  src/scene_import.cpp
  src/texture_loading.cpp
  src/three_ds_cameras.cpp
)
# VRML 2.0 comes through VTK's importer when the build finds VTK (DESIGN.md: VTK enters the core
# only here). IBL_WITH_VTK=OFF leaves it out even where VTK is installed.
option(IBL_WITH_VTK "Read VRML 2.0 through VTK when VTK is found" ON)
if(IBL_WITH_VTK)
  find_package(VTK 9 QUIET COMPONENTS IOImport RenderingCore FiltersCore CommonCore)
endif()
if(VTK_FOUND)
  target_sources(ibl PRIVATE src/vrml_import.cpp)
  target_compile_definitions(ibl PRIVATE IBL_HAVE_VTK)
  target_link_libraries(ibl PRIVATE VTK::IOImport VTK::RenderingCore VTK::FiltersCore VTK::CommonCore)
  message(STATUS "libibl: VRML import through VTK ${VTK_VERSION}")
else()
  message(STATUS "libibl: VTK not found, VRML import left out")
endif()
# The built-in demo: procedural sky probe and cloister scene (issue 3).
target_sources(ibl PRIVATE
  src/solar_position.cpp
  src/sky_model.cpp
  src/demo_geometry.cpp
  src/procedural_textures.cpp
  src/demo_scene.cpp
)
# OpenGL: headless context, renderer, shaders (issue 3).
# GLOBAL: the GPU tone mapping test and benchmark make their own textures with it.
pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET GLOBAL epoxy)
pkg_check_modules(egl REQUIRED IMPORTED_TARGET egl)
# The interactive viewer's window and input.
pkg_check_modules(glfw3 REQUIRED IMPORTED_TARGET glfw3)
# The GLSL files are embedded into the library, so every front end draws with the same text.
set(IBL_SHADERS
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/blinn_phong.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/blinn_phong.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shadow_depth.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shadow_depth.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/background.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/background.frag
  # Tone mapping on the GPU (issue 4): the curves, the statistics and the local operator's passes.
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tonemap_curves.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tonemap_statistics.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tonemap_statistics.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tonemap_statistics_reduce.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tonemap_percentile.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tonemap_blur.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tonemap_activity.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tonemap.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tonemap.frag
  # The calibration viewer (issue 5): the local image and the job's geometry over it.
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/calibration_image.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/calibration_image.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/calibration_overlay.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/calibration_overlay.frag)
set(IBL_SHADER_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/shader_source.cpp)
add_custom_command(OUTPUT ${IBL_SHADER_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${IBL_SHADER_SOURCE} "-DSHADERS=${IBL_SHADERS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${IBL_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)
target_sources(ibl PRIVATE
  src/gl_context.cpp
  src/gl_name.cpp
  src/gl_program.cpp
  src/gl_texture.cpp
  src/gl_framebuffer.cpp
  src/gl_mesh.cpp
  src/mesh_tangents.cpp
  src/shadow_plan.cpp
  src/renderer.cpp
  src/gpu_tone_mapper.cpp
  ${IBL_SHADER_SOURCE}
)
# The GLFW viewer (issue 3).
target_sources(ibl PRIVATE
  src/orbit_camera.cpp
  src/glfw_window.cpp
  src/viewer.cpp
  src/calibration_viewer.cpp
)
# Radiosity (issue 5).
target_sources(ibl PRIVATE
  src/patch_mesh.cpp
  src/ray_caster.cpp
  src/form_factors.cpp
  src/radiosity_model.cpp
  src/radiosity_solver.cpp
  src/distant_hemisphere.cpp
)
# Compositing (issue 5).
target_sources(ibl PRIVATE
  src/composite_job.cpp
  src/compositor.cpp
  src/camera_calibration.cpp
)
set_source_files_properties(${IBL_SHADER_SOURCE} PROPERTIES INCLUDE_DIRECTORIES ${CMAKE_CURRENT_SOURCE_DIR}/src)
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
  PRIVATE PkgConfig::OpenImageIO PkgConfig::assimp nlohmann_json::nlohmann_json OpenSSL::Crypto Threads::Threads PkgConfig::epoxy PkgConfig::egl PkgConfig::glfw3)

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
