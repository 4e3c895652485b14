# Unit tests (Boost.Test), one executable per source file, mirroring lib/.
# Each registers as ctest "unit.<folder>.<name>" with label "unit": they run
# in seconds each (time limits scaled by POLYDEM_TIME_FACTOR, top level).
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)

add_library(polydem_test_main OBJECT support/main.cpp)
target_compile_definitions(polydem_test_main PUBLIC BOOST_TEST_DYN_LINK)
target_link_libraries(polydem_test_main PUBLIC Boost::unit_test_framework polydem_warnings)

function(polydem_unit_test folder name)
  set(target test_${folder}_${name})
  add_executable(${target} ${folder}/test_${name}.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE polydem::polydem polydem::scene polydem::analysis polydem_test_main polydem_warnings)
  target_compile_definitions(${target} PRIVATE POLYDEM_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                               POLYDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME unit.${folder}.${name} COMMAND ${target})
  set_tests_properties(unit.${folder}.${name} PROPERTIES LABELS unit TIMEOUT ${polydem_unit_timeout})
endfunction()

polydem_unit_test(core error)
polydem_unit_test(core exact_sum)
polydem_unit_test(exec team_share)
polydem_unit_test(exec team_barrier)
polydem_unit_test(exec team_choice)
polydem_unit_test(exec thread_pool)
polydem_unit_test(geometry polygon)
polydem_unit_test(geometry shapes)
polydem_unit_test(geometry voronoi)
polydem_unit_test(geometry overlap_polygon_polygon)
polydem_unit_test(geometry overlap_disc)
polydem_unit_test(geometry shape)
polydem_unit_test(geometry overlap_wall)
polydem_unit_test(geometry clip)
polydem_unit_test(geometry separation)
polydem_unit_test(state box)
polydem_unit_test(state particles)
polydem_unit_test(neighbor pair_list)
polydem_unit_test(contact laws)
polydem_unit_test(contact user_law)
polydem_unit_test(contact law_consistency)
polydem_unit_test(observe clusters)
polydem_unit_test(observe structure)
polydem_unit_test(observe speeds)
polydem_unit_test(observe fields)
polydem_unit_test(integrate integrator)
polydem_unit_test(integrate time_step)
polydem_unit_test(simulation system)
polydem_unit_test(simulation impact)
polydem_unit_test(simulation determinism)
polydem_unit_test(simulation initial_state)
# Teams of 2 and 3 threads under the sanitizers take 15 s alone, several times that on a loaded machine:
# beside two busy threads on the 2 cores (ctest -j2, 2026-12-24) unit.simulation.system took 148 s
# (idle 4.9 s) and system_activity 281 s (idle 7.3 s); determinism (idle 8.4 s) ran past its 120 s.
# Since the teams' threads ask for a short scheduler slice (exec/wait_slice.hpp), the same three
# beside two busy programs (ctest -j2, Release): 46, 109 and 55 s (without the slice: 34, 298, 311 s).
# In five whole loaded suite runs (ctest -LE slow -j2 beside two busy programs, Release, 2026-12-24):
# system 52 s at most, determinism 64 s, system_activity 234 s (the team limit, 600 s, is 2.6x that).
set_tests_properties(unit.simulation.system unit.simulation.determinism PROPERTIES TIMEOUT ${polydem_team_timeout})
polydem_unit_test(scene scene_file)
polydem_unit_test(scene scene)
polydem_unit_test(scene state_file)
polydem_unit_test(analysis decay_fit)

# The exported package works for another project (find_package + link).
add_test(NAME unit.install.find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check
                 -DPARALLEL=${POLYDEM_HAVE_PARALLEL} -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(unit.install.find_package PROPERTIES LABELS unit TIMEOUT 300)
polydem_unit_test(simulation system_activity)
# The activity tests run teams too (a sanitized CI run once took over 120 s).
set_tests_properties(unit.simulation.system_activity PROPERTIES TIMEOUT ${polydem_team_timeout})

# The analysis scripts of validation/ (strong_decay.py, dt_study.py) on
# synthetic run folders with known answers: any python3 (standard library).
if(DEFINED Python3_EXECUTABLE)
  set(polydem_script_python ${Python3_EXECUTABLE})
else()
  find_program(polydem_script_python python3)
endif()
if(polydem_script_python)
  add_test(NAME unit.scripts.validation
           COMMAND ${polydem_script_python} -W error::ResourceWarning
                   ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_validation_scripts.py -v)
  set_tests_properties(unit.scripts.validation PROPERTIES LABELS unit TIMEOUT 120
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

# The Python module's tests (pytest, label python): the module against the
# C++ API (python_reference prints the state hash of a scene run from C++)
# and against physics, its errors, and the examples in apps/python.
if(POLYDEM_HAVE_PYTHON)
  add_executable(python_reference python/reference.cpp)
  target_link_libraries(python_reference PRIVATE polydem::polydem polydem::scene polydem_warnings)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT ${polydem_app_timeout}
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;POLYDEM_REFERENCE=$<TARGET_FILE:python_reference>;POLYDEM_RUN=$<TARGET_FILE:polydem-run>;POLYDEM_SOURCE=${PROJECT_SOURCE_DIR};POLYDEM_PYTHON=${Python3_EXECUTABLE};MPLBACKEND=Agg")
endif()

# polydem.parallel from Python (mpi4py) on 2 and 3 ranks.
if(POLYDEM_HAVE_PYTHON_PARALLEL)
  foreach(ranks 2 3)
    add_test(NAME mpi.python.ranks${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root ${MPIEXEC_NUMPROC_FLAG} ${ranks}
                     ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/parallel_check.py
                     ${PROJECT_SOURCE_DIR}/data/scenes/quick.toml ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(mpi.python.ranks${ranks} PROPERTIES LABELS mpi TIMEOUT ${polydem_team_timeout}
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;OMPI_MCA_mpi_yield_when_idle=1")
  endforeach()
endif()

# One system over MPI ranks (label mpi): the determinism scenes on 1 to 4
# ranks, oversubscribed on this machine's cores, with 1 and 2 threads per
# rank, must end in the state of one process (tests/parallel/test_domain.cpp).
if(POLYDEM_HAVE_PARALLEL)
  add_executable(test_parallel_domain parallel/test_domain.cpp)
  target_include_directories(test_parallel_domain PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_parallel_domain PRIVATE polydem::parallel polydem_warnings)
  foreach(ranks 1 2 3 4)
    foreach(threads 1 2)
      set(name mpi.domain.ranks${ranks}_threads${threads})
      add_test(NAME ${name}
               COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root ${MPIEXEC_NUMPROC_FLAG} ${ranks}
                       $<TARGET_FILE:test_parallel_domain> --threads ${threads})
      set_tests_properties(${name} PROPERTIES LABELS mpi TIMEOUT ${polydem_team_timeout}
        ENVIRONMENT "OMPI_MCA_mpi_yield_when_idle=1")
    endforeach()
  endforeach()
  # The gathers and the start's hand-out in pieces of 97 bytes (1 GiB in a
  # run; a record then spans pieces): the same states and checkpoints.
  add_test(NAME mpi.domain.ranks3_pieces
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root ${MPIEXEC_NUMPROC_FLAG} 3
                   $<TARGET_FILE:test_parallel_domain> --piece 97)
  set_tests_properties(mpi.domain.ranks3_pieces PROPERTIES LABELS mpi TIMEOUT ${polydem_team_timeout}
    ENVIRONMENT "OMPI_MCA_mpi_yield_when_idle=1")
endif()
