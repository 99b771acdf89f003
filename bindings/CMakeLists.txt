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

file(GLOB IBL_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/ibl/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/python/ibl/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/python/ibl/py.typed)
foreach(f ${IBL_PY_FILES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${IBL_PYTHON_BUILD_DIR}/ibl/${n} COPYONLY)
endforeach()

install(TARGETS _ibl LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/ibl)
install(FILES ${IBL_PY_FILES} DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/ibl)
