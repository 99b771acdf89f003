# Scenes: cameras, meshes, materials, textures, and their import from model files.
ibl_stage(scene
  DEPENDS core
  PUBLIC_HEADERS camera.hpp scene.hpp
  SOURCES
    camera.cpp
    diffuse_albedo.cpp
    mesh_tangents.cpp
    ply_header.cpp
    scene.cpp
    scene_export.cpp
    scene_import.cpp
    texture_loading.cpp
    three_ds_cameras.cpp
    diffuse_albedo.hpp
    mesh_tangents.hpp
    ply_header.hpp
    texture_loading.hpp
    three_ds_cameras.hpp
    vrml_import.hpp
    vtk_actor_mesh.hpp
  LINKS PkgConfig::assimp PkgConfig::OpenImageIO)
if(VTK_FOUND)
  target_sources(ibl_scene PRIVATE vrml_import.cpp vtk_actor_mesh.cpp)
  target_compile_definitions(ibl_scene PRIVATE IBL_HAVE_VTK)
  set(vtk_components VTK::IOImport VTK::RenderingCore VTK::FiltersCore VTK::CommonCore)
  target_link_libraries(ibl_scene PRIVATE ${vtk_components})
  target_link_libraries(ibl PRIVATE ${vtk_components})
  message(STATUS "libibl: VRML import through VTK ${VTK_VERSION}")
else()
  message(STATUS "libibl: VTK not found, VRML import left out")
endif()
