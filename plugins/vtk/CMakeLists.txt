# plugins/vtk: vtkIBLPass, an external VTK module built against the system's VTK and wrapped for
# its Python (docs/vtk.md). The wrapped package lands beside libibl's in <build>/python:
# `from ibl_vtk import vtkIBLPass`.
# vtk_module_build builds what BUILD_SHARED_LIBS says; the wrapping needs a shared module.
set(BUILD_SHARED_LIBS ON)
vtk_module_scan(
  MODULE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/IBLRendering/vtk.module
  REQUEST_MODULES IBL::IBLRendering
  PROVIDES_MODULES ibl_vtk_modules
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${ibl_vtk_modules}
  INSTALL_EXPORT IBLRendering
  ARCHIVE_DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR}
  HEADERS_DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ibl_vtk
  CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ibl_vtk
  ENABLE_WRAPPING ${IBL_BUILD_PYTHON}
  VERSION ${PROJECT_VERSION})

if(IBL_BUILD_PYTHON)
  vtk_module_wrap_python(
    MODULES ${ibl_vtk_modules}
    TARGET IBL::ibl_vtk_python
    PYTHON_PACKAGE ibl_vtk
    MODULE_DESTINATION python
    LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR}
    CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ibl_vtk
    INSTALL_HEADERS OFF
    BUILD_STATIC OFF)
  configure_file(python/ibl_vtk/__init__.py ${CMAKE_BINARY_DIR}/python/ibl_vtk/__init__.py COPYONLY)
endif()

# The C++ example (examples/vtk_cpp), built as a user's project would link the pass.
add_executable(vtk_ibl_example ${PROJECT_SOURCE_DIR}/examples/vtk_cpp/vtk_ibl_example.cxx)
target_link_libraries(vtk_ibl_example PRIVATE IBL::IBLRendering VTK::FiltersSources VTK::IOImage
                      VTK::InteractionStyle VTK::RenderingOpenGL2)
vtk_module_autoinit(TARGETS vtk_ibl_example MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle)
