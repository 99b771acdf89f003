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

# The library is built from stages, one folder of src/ each, bottom first (docs/architecture.md).
# A stage is an object library that may include only its own files and those of the stages it
# DEPENDS on, directly or through them; cmake/check_stages.cmake holds that before every build.
set(IBL_STAGE_MANIFEST ${CMAKE_CURRENT_BINARY_DIR}/stages.txt)
file(WRITE ${IBL_STAGE_MANIFEST} "")
function(ibl_stage name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "DEPENDS;PUBLIC_HEADERS;SOURCES;LINKS")
  set(below "")
  foreach(dep IN LISTS arg_DEPENDS)
    if(NOT TARGET ibl_${dep})
      message(FATAL_ERROR "libibl stage ${name}: DEPENDS ${dep}, which is no stage declared before it")
    endif()
    get_property(dep_below GLOBAL PROPERTY IBL_STAGE_BELOW_${dep})
    list(APPEND below ${dep} ${dep_below})
  endforeach()
  list(REMOVE_DUPLICATES below)
  set_property(GLOBAL PROPERTY IBL_STAGE_BELOW_${name} "${below}")
  list(JOIN below " " below_text)
  list(JOIN arg_PUBLIC_HEADERS " " headers_text)
  file(APPEND ${IBL_STAGE_MANIFEST} "${name} below ${below_text} headers ${headers_text}\n")

  add_library(ibl_${name} OBJECT ${arg_SOURCES})
  target_include_directories(ibl_${name} PRIVATE ${PROJECT_SOURCE_DIR}/libibl/include ${PROJECT_SOURCE_DIR}/libibl/src)
  target_compile_features(ibl_${name} PRIVATE cxx_std_20)
  target_compile_options(ibl_${name} PRIVATE -Wall -Wextra -Wpedantic)
  target_link_libraries(ibl_${name} PRIVATE glm::glm ${arg_LINKS})
  add_dependencies(ibl_${name} ibl_stage_check)
  target_link_libraries(ibl PRIVATE ibl_${name} ${arg_LINKS})
  list(TRANSFORM arg_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  list(TRANSFORM arg_PUBLIC_HEADERS PREPEND ${PROJECT_SOURCE_DIR}/libibl/include/ibl/)
  set_property(GLOBAL APPEND PROPERTY IBL_STAGE_FILES ${arg_SOURCES} ${arg_PUBLIC_HEADERS})
endfunction()

# OpenGL: epoxy is GLOBAL because the GPU tone mapping test and benchmark make their own textures.
pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET GLOBAL epoxy)
pkg_check_modules(egl REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(glfw3 REQUIRED IMPORTED_TARGET glfw3)
# VRML 2.0 comes through VTK's importer when the build finds VTK (DESIGN.md: VTK enters the core
# only there, in the scene stage). IBL_WITH_VTK=OFF leaves it out even where VTK is installed.
option(IBL_WITH_VTK "Read VRML 2.0 through VTK when VTK is found" ON)
if(IBL_WITH_VTK)
  find_package(VTK 9 QUIET COMPONENTS IOImport RenderingCore FiltersCore CommonCore)
endif()

add_custom_target(ibl_stage_check)
foreach(stage core probe scene radiosity lights indirect gl demo tonemap render composite viewers)
  add_subdirectory(src/${stage})
endforeach()
get_property(IBL_STAGE_FILES GLOBAL PROPERTY IBL_STAGE_FILES)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/stages.checked
  COMMAND ${CMAKE_COMMAND} -DMANIFEST=${IBL_STAGE_MANIFEST} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DSTAMP=${CMAKE_CURRENT_BINARY_DIR}/stages.checked -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_stages.cmake
  DEPENDS ${IBL_STAGE_FILES} ${IBL_STAGE_MANIFEST} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_stages.cmake
  COMMENT "Checking that every #include points to the same stage or one below"
  VERBATIM)
add_custom_target(ibl_stage_check_run DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/stages.checked)
add_dependencies(ibl_stage_check ibl_stage_check_run)

add_library(ibl::ibl ALIAS ibl)
set_target_properties(ibl PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  DEFINE_SYMBOL IBL_BUILDING_LIBRARY)
target_include_directories(ibl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ibl PUBLIC cxx_std_20)
# glm is part of the public API (directions and colours are glm vectors).
target_link_libraries(ibl PUBLIC glm::glm)

install(TARGETS ibl EXPORT iblTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ibl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT iblTargets NAMESPACE ibl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ibl)
# The build tree is a package too: a consumer (plugins/vtk's C++ example, a user's project)
# finds it with -Dibl_DIR=<build>/libibl without installing.
export(EXPORT iblTargets NAMESPACE ibl:: FILE ${CMAKE_CURRENT_BINARY_DIR}/iblTargets.cmake)

include(CMakePackageConfigHelpers)
configure_package_config_file(iblConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/iblConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ibl)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/iblConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/iblConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/iblConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ibl)
