cmake_minimum_required(VERSION 3.25)
project(libibl VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Image-based lighting of CAD models from HDR light probes")

option(IBL_BUILD_PYTHON "Build the Python bindings (module ibl._ibl)" ON)
option(IBL_BUILD_TESTS "Build the GoogleTest suite and register the pytest suite" ON)
option(IBL_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(IBL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IBL_FUZZ "Build the libFuzzer targets under fuzz/ (clang; with IBL_SANITIZE for their reports)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(IBL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(IBL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IBL_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
  endif()
  # Coverage for libFuzzer's guidance in everything; the targets link its driver (fuzz/).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)

if(IBL_BUILD_PYTHON)
  # Debian's VTK and FreeCAD run on /usr/bin/python3: pass -DPython3_EXECUTABLE=/usr/bin/python3.
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
endif()

# plugins/vtk where VTK (with its Python wrapping tools, for the bindings) is found. Found before
# libibl's own VTK (the VRML importer's components), so that VTK's targets are imported once.
option(IBL_BUILD_VTK_PLUGIN "Build the VTK render pass (plugins/vtk) where VTK is found" ON)
if(IBL_BUILD_VTK_PLUGIN)
  # IOImport: libibl's VRML importer's, so that one find brings every third-party package VTK needs.
  set(ibl_vtk_components CommonCore CommonDataModel CommonExecutionModel CommonMath FiltersCore FiltersSources
      IOImage IOImport InteractionStyle RenderingCore RenderingOpenGL2)
  if(IBL_BUILD_PYTHON)
    list(APPEND ibl_vtk_components Python WrappingPythonCore)
  endif()
  # Debian's VTK::InteractionStyle reaches VTK::mpi through its private dependencies, and that
  # names MPI::MPI_C: MPI's C toolchain must be found where VTK's targets are (mpi-default-dev
  # comes with libvtk9-dev). Nothing of libibl uses MPI.
  enable_language(C)
  find_package(MPI QUIET COMPONENTS C)
  find_package(VTK 9.1 QUIET COMPONENTS ${ibl_vtk_components})
  if(VTK_FOUND)
    message(STATUS "libibl: the VTK render pass against VTK ${VTK_VERSION}")
  else()
    message(STATUS "libibl: VTK 9.1 not found, the VTK render pass left out (scripts/setup.sh installs it)")
  endif()
endif()

add_subdirectory(libibl)
if(IBL_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(IBL_BUILD_VTK_PLUGIN AND VTK_FOUND)
  add_subdirectory(plugins/vtk)
endif()
if(IBL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IBL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(IBL_FUZZ)
  add_subdirectory(fuzz)
endif()
