# ctest script: install polydem into a scratch prefix, build the consumer
# project against it with find_package, and run it.
# With polydem::parallel built, the consumer must find it too and its MPI
# program must run on 2 ranks (oversubscribed).
# Arguments: -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DMPIEXEC=... -DPARALLEL=ON]
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build
                -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "building the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the consumer failed (${rc})")
endif()
if(PARALLEL)
  if(NOT EXISTS ${WORK_DIR}/build/consumer_parallel)
    message(FATAL_ERROR "the installed polydem has no polydem::parallel (find_package(polydem COMPONENTS parallel))")
  endif()
  execute_process(COMMAND ${MPIEXEC} --oversubscribe --allow-run-as-root -n 2 ${WORK_DIR}/build/consumer_parallel
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "the parallel consumer failed on 2 ranks (${rc})")
  endif()
endif()
