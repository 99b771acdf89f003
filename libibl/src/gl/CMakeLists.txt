# OpenGL: the headless context, GL objects, programs and the embedded shaders.
ibl_stage(gl
  DEPENDS scene
  PUBLIC_HEADERS gl_context.hpp
  SOURCES
    gl_context.cpp
    gl_framebuffer.cpp
    gl_mesh.cpp
    gl_name.cpp
    gl_program.cpp
    gl_texture.cpp
    gl_framebuffer.hpp
    gl_mesh.hpp
    gl_name.hpp
    gl_program.hpp
    gl_state_guard.hpp
    gl_texture.hpp
    shader_source.hpp
  LINKS PkgConfig::epoxy PkgConfig::egl)

# The GLSL files under libibl/shaders/ are embedded into the library, so every front end draws
# with the same text; a shader is named by its path there ("render/lighting.frag").
set(IBL_SHADER_DIR ${PROJECT_SOURCE_DIR}/libibl/shaders)
file(GLOB IBL_SHADERS CONFIGURE_DEPENDS ${IBL_SHADER_DIR}/*/*.vert ${IBL_SHADER_DIR}/*/*.frag
     ${IBL_SHADER_DIR}/*/*.comp ${IBL_SHADER_DIR}/*/*.glsl)
set(IBL_SHADER_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/shader_source.cpp)
add_custom_command(OUTPUT ${IBL_SHADER_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${IBL_SHADER_SOURCE} -DSHADER_DIR=${IBL_SHADER_DIR}
          "-DSHADERS=${IBL_SHADERS}" -P ${PROJECT_SOURCE_DIR}/libibl/cmake/embed_shaders.cmake
  DEPENDS ${IBL_SHADERS} ${PROJECT_SOURCE_DIR}/libibl/cmake/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)
target_sources(ibl_gl PRIVATE ${IBL_SHADER_SOURCE})
