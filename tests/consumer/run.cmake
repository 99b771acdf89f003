# ctest driver: the consumer project finds libibl twice, configured, built and run each time:
# installed into a scratch prefix, and in the build tree itself (-Dibl_DIR=<build>/libibl).
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "install failed")
endif()

function(build_and_run name)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/${name} -G Ninja ${ARGN} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "find_package(ibl) from the ${name} failed")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/${name} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "consumer build against the ${name} failed")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${LIBRARY_PATH} ${WORK}/${name}/consumer
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "consumer built against the ${name} failed to run")
  endif()
endfunction()

set(LIBRARY_PATH ${WORK}/prefix/lib)
build_and_run(installed -DCMAKE_PREFIX_PATH=${WORK}/prefix)
# The build tree's library is found through its absolute path (its RPATH): no search path.
set(LIBRARY_PATH "")
build_and_run(build-tree -Dibl_DIR=${BUILD_DIR}/libibl)
