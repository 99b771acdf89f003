cmake_minimum_required(VERSION 3.25)
project(libibl VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Image-based lighting of CAD models from HDR light probes")

option(IBL_BUILD_PYTHON "Build the Python bindings (module ibl._ibl)" ON)
option(IBL_BUILD_TESTS "Build the GoogleTest suite and register the pytest suite" ON)
option(IBL_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(IBL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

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

include(GNUInstallDirs)

if(IBL_BUILD_PYTHON)
  # Debian's VTK and FreeCAD run on /usr/bin/python3: pass -DPython3_EXECUTABLE=/usr/bin/python3.
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
endif()

add_subdirectory(libibl)
if(IBL_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(IBL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IBL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
