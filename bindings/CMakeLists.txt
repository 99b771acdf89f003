set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 REQUIRED CONFIG)

# The package is assembled in the build tree (ibl/*.py plus the extension) so tests and the
# command line run it from there: PYTHONPATH=<build>/python.
set(IBL_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
pybind11_add_module(_ibl MODULE
  src/module.cpp
  src/bind_core.cpp
  src/bind_probe.cpp
  src/bind_lights.cpp
  src/bind_scene.cpp
  src/bind_indirect.cpp
  src/bind_gl.cpp
  src/bind_render.cpp
  src/bind_tonemap.cpp
  src/bind_radiosity.cpp
  src/bind_composite.cpp
  src/bind_viewers.cpp
  src/bind_demo.cpp)
target_link_libraries(_ibl PRIVATE ibl::ibl)
target_compile_definitions(_ibl PRIVATE IBL_VERSION="${PROJECT_VERSION}")
set_target_properties(_ibl PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${IBL_PYTHON_BUILD_DIR}/ibl
  BUILD_RPATH "$<TARGET_FILE_DIR:ibl>"
  INSTALL_RPATH "$ORIGIN/../../..")

# Recursive, with paths relative to ibl/, so subpackages (ibl/cli/) keep their folder in the build
# tree and in the installed package.
set(IBL_PY_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/python/ibl)
file(GLOB_RECURSE IBL_PY_FILES CONFIGURE_DEPENDS RELATIVE ${IBL_PY_SOURCE_DIR}
     ${IBL_PY_SOURCE_DIR}/*.py ${IBL_PY_SOURCE_DIR}/*.pyi ${IBL_PY_SOURCE_DIR}/py.typed)
foreach(f ${IBL_PY_FILES})
  configure_file(${IBL_PY_SOURCE_DIR}/${f} ${IBL_PYTHON_BUILD_DIR}/ibl/${f} COPYONLY)
  get_filename_component(folder ${f} DIRECTORY)
  install(FILES ${IBL_PY_SOURCE_DIR}/${f} DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/ibl/${folder})
endforeach()

install(TARGETS _ibl LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/ibl)
