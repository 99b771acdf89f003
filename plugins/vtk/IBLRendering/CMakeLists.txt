# The pass and the conversion of VTK surfaces it shares with libibl's VRML importer (compiled here
# too: libibl's API carries no VTK types).
vtk_module_add_module(IBL::IBLRendering
  CLASSES vtkIBLPass
  SOURCES ${PROJECT_SOURCE_DIR}/libibl/src/scene/vtk_actor_mesh.cpp
  PRIVATE_HEADERS ${PROJECT_SOURCE_DIR}/libibl/src/scene/vtk_actor_mesh.hpp)
vtk_module_include(IBL::IBLRendering PRIVATE ${PROJECT_SOURCE_DIR}/libibl/src/scene)
vtk_module_link(IBL::IBLRendering PRIVATE ibl::ibl)
vtk_module_compile_features(IBL::IBLRendering PRIVATE cxx_std_20)
