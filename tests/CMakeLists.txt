find_package(GTest REQUIRED)

# Every tests/cpp/<stage>/test_*.cpp is one GoogleTest file of the single test binary; the folders
# mirror libibl/src's stages, and tests/cpp itself holds what the tests share.
file(GLOB IBL_CPP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/*/test_*.cpp)
add_executable(ibl_tests ${IBL_CPP_TESTS} cpp/test_data.cpp)
# epoxy: test_gpu_tone_mapping.cpp makes its own textures and framebuffers.
target_link_libraries(ibl_tests PRIVATE ibl::ibl GTest::gtest_main PkgConfig::epoxy)
target_include_directories(ibl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_compile_definitions(ibl_tests PRIVATE IBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
# The GLFW window suites (on their own Xvfb): their X11 allocations are outside LeakSanitizer's
# view already (VirtualDisplayTest), and under clang 14 its exit-time check crashed in its own
# thread-stopping tracer in those processes ("Tracer caught signal 11", CI at cd7f679, twice in a
# row, never reproduced outside CI), so the sanitized build runs them without the check.
set(IBL_WINDOW_SUITES "ViewerTest.*:CalibrationViewerTest.*")
if(IBL_SANITIZE)
  set(IBL_TEST_ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_suppressions.txt")
  set(IBL_WINDOW_TEST_ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
else()
  set(IBL_TEST_ENVIRONMENT "")
  set(IBL_WINDOW_TEST_ENVIRONMENT "")
endif()
# GLContext.ChildWithoutDriver runs only as the child process of GLContext.NoDriverGivesAClearError.
gtest_discover_tests(ibl_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-GLContext.ChildWithoutDriver:${IBL_WINDOW_SUITES}"
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "${IBL_TEST_ENVIRONMENT}")
gtest_discover_tests(ibl_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${IBL_WINDOW_SUITES}"
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "${IBL_WINDOW_TEST_ENVIRONMENT}")

# The stage check itself must be able to fail: a tree with an include from core up to render.
add_test(NAME stage_check_refuses_upward_include
  COMMAND ${CMAKE_COMMAND} -DMANIFEST=${CMAKE_CURRENT_SOURCE_DIR}/stage_check/upward/stages.txt
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/stage_check/upward
          -P ${PROJECT_SOURCE_DIR}/libibl/cmake/check_stages.cmake)
set_tests_properties(stage_check_refuses_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "src/core/low.cpp \\(stage core\\) includes \"render/high.hpp\" of stage render, which core does not depend on.*include/ibl/loose.hpp belongs to no stage|include/ibl/loose.hpp belongs to no stage.*src/core/low.cpp \\(stage core\\) includes \"render/high.hpp\" of stage render")

if(IBL_BUILD_PYTHON)
  # The Python suite runs against the freshly built package in the build tree.
  add_test(NAME pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${IBL_PYTHON_BUILD_DIR};IBL_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 1200)
endif()

# The FreeCAD workbench's tests in FreeCAD's own headless interpreter (scripts/setup.sh installs
# FreeCAD). Not in a sanitizer build: FreeCAD cannot load a module built with the sanitizers.
# The GUI test runs FreeCAD under Xvfb (tests/freecad/run_gui_test.sh).
find_program(IBL_FREECADCMD freecadcmd)
find_program(IBL_FREECAD freecad)
find_program(IBL_XVFB_RUN xvfb-run)
if(IBL_BUILD_PYTHON AND NOT IBL_SANITIZE)
  if(IBL_FREECADCMD AND IBL_FREECAD AND IBL_XVFB_RUN)
    add_test(NAME freecad_workbench
      COMMAND ${IBL_FREECADCMD} ${CMAKE_CURRENT_SOURCE_DIR}/freecad/run_workbench_tests.py)
    set_tests_properties(freecad_workbench PROPERTIES
      ENVIRONMENT "PYTHONPATH=${IBL_PYTHON_BUILD_DIR};IBL_FREECAD_PLUGIN=${PROJECT_SOURCE_DIR}/plugins/freecad"
      TIMEOUT 600)
    add_test(NAME freecad_workbench_gui
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/freecad/run_gui_test.sh ${PROJECT_SOURCE_DIR}/plugins/freecad
              ${IBL_PYTHON_BUILD_DIR})
    set_tests_properties(freecad_workbench_gui PROPERTIES TIMEOUT 600 RESOURCE_LOCK xvfb)
  else()
    message(WARNING "freecad, freecadcmd or xvfb-run not found: the FreeCAD workbench's tests are left out "
                    "(scripts/setup.sh installs them)")
  endif()
endif()

# find_package(ibl) from an installed copy, in a project of its own (a plain build: the consumer
# is compiled without the sanitizers a sanitizer build's library needs).
if(NOT IBL_SANITIZE)
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(find_package_consumer PROPERTIES TIMEOUT 300)
endif()

# The VTK pass in VTK's own Python under Xvfb (tests/vtk); not in a sanitizer build, as FreeCAD.
# One Xvfb at a time: two `xvfb-run -a` starting together can pick the same display. -noreset: an X
# server resets when its last client leaves, and a window opened meanwhile finds no server (VTK:
# "bad X server connection", then abort()); each test closes all its windows, so without it about
# one run in four aborted.
if(IBL_BUILD_PYTHON AND NOT IBL_SANITIZE AND TARGET IBL::IBLRendering)
  if(IBL_XVFB_RUN)
    add_test(NAME vtk_pass
      COMMAND ${IBL_XVFB_RUN} -a -s "-screen 0 1280x1024x24 -noreset"
              ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/vtk)
    set_tests_properties(vtk_pass PROPERTIES
      ENVIRONMENT "PYTHONPATH=${IBL_PYTHON_BUILD_DIR};IBL_SOURCE_DIR=${PROJECT_SOURCE_DIR};IBL_VTK_EXAMPLE=$<TARGET_FILE:vtk_ibl_example>"
      TIMEOUT 600 RESOURCE_LOCK xvfb)
  else()
    message(WARNING "xvfb-run not found: the VTK pass's tests are left out (scripts/setup.sh installs it)")
  endif()
endif()
