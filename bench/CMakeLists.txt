# Each bench/bench_*.cpp is a program that prints figures; none passes or fails.
file(GLOB IBL_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${IBL_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ibl::ibl)
  target_compile_definitions(${name} PRIVATE IBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Scenes are built with the tests' shape helpers.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)
endforeach()
# The GPU column times the pass on a texture already uploaded, which it makes with epoxy.
target_link_libraries(bench_tone_mapping PRIVATE PkgConfig::epoxy)
