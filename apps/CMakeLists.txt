if(POLYDEM_BUILD_APPS)
  add_executable(polydem-demo demo/main.cpp)
  target_link_libraries(polydem-demo PRIVATE polydem::polydem polydem_warnings)
  find_package(CLI11 REQUIRED)
  # What every program needs to write files safely (atomic writes, helper
  # programs without a shell, owned output folders).
  add_library(polydem_app_files STATIC common/files.cpp common/output_folder.cpp)
  target_link_libraries(polydem_app_files PUBLIC polydem::polydem PRIVATE polydem_warnings)
  add_executable(polydem-restitution restitution/main.cpp)
  target_link_libraries(polydem-restitution PRIVATE polydem::polydem polydem_app_files CLI11::CLI11 polydem_warnings)
  find_package(GSL REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg)
  # The run driver (CoolingRun, output files, pictures, VTK): polydem-run and polydem-sweep.
  add_library(polydem_run_driver STATIC run/cooling_run.cpp run/checkpoint.cpp run/sampling.cpp run/summary.cpp
              run/gas.cpp run/output_files.cpp run/picture.cpp run/vtk_file.cpp run/gsd_file.cpp run/trajectory.cpp)
  target_link_libraries(polydem_run_driver PUBLIC polydem::scene polydem_app_files GSL::gsl PkgConfig::CAIRO PRIVATE polydem_warnings)
  # One system over MPI ranks (mpirun -np K polydem-run), with polydem::parallel.
  if(POLYDEM_HAVE_PARALLEL)
    target_link_libraries(polydem_run_driver PUBLIC polydem::parallel)
    target_compile_definitions(polydem_run_driver PUBLIC POLYDEM_HAVE_PARALLEL)
  endif()
  add_executable(polydem-run run/main.cpp)
  target_link_libraries(polydem-run PRIVATE polydem_run_driver CLI11::CLI11 polydem_warnings)
  # Ensembles; with Open MPI (optional) members run on the ranks of mpirun.
  add_executable(polydem-sweep sweep/main.cpp sweep/ensemble.cpp sweep/claims.cpp)
  target_link_libraries(polydem-sweep PRIVATE polydem_run_driver polydem::analysis CLI11::CLI11 polydem_warnings)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND AND POLYDEM_MPI)
    target_link_libraries(polydem-sweep PRIVATE MPI::MPI_CXX)
    target_compile_definitions(polydem-sweep PRIVATE POLYDEM_HAVE_MPI)
    message(STATUS "polydem-sweep: with MPI (${MPI_CXX_LIBRARY_VERSION_STRING})")
  else()
    message(STATUS "polydem-sweep: without MPI (members run one after another)")
  endif()
  add_executable(polydem-example example/main.cpp)
  target_link_libraries(polydem-example PRIVATE polydem::polydem polydem_warnings)
  install(TARGETS polydem-demo polydem-restitution polydem-run polydem-sweep polydem-example RUNTIME DESTINATION bin)

  # The apps as a user runs them (label app): the main job end to end, bad
  # command lines, and SIGKILL at random moments with resume.
  if(POLYDEM_BUILD_TESTS)
    set(app_tests ${PROJECT_SOURCE_DIR}/tests/apps)
    add_test(NAME app.run.quick
             COMMAND bash ${app_tests}/quick_run.sh $<TARGET_FILE:polydem-run>
                     ${PROJECT_SOURCE_DIR}/data/scenes/quick.toml ${CMAKE_CURRENT_BINARY_DIR}/test-quick)
    add_test(NAME app.bad_command_lines
             COMMAND bash ${app_tests}/bad_command_lines.sh $<TARGET_FILE:polydem-run>
                     $<TARGET_FILE:polydem-restitution> ${app_tests}/bad_command_lines.md
                     ${CMAKE_CURRENT_BINARY_DIR}/test-bad-command-lines)
    add_test(NAME app.run.kill_and_resume
             COMMAND bash ${app_tests}/kill_and_resume.sh $<TARGET_FILE:polydem-run> ${app_tests}/kill_scene.toml
                     ${CMAKE_CURRENT_BINARY_DIR}/test-kill 20)
    add_test(NAME app.run.disk_faults
             COMMAND bash ${app_tests}/disk_faults.sh $<TARGET_FILE:polydem-run> ${app_tests}/kill_scene.toml
                     ${PROJECT_SOURCE_DIR}/data/scenes/quick.toml ${CMAKE_CURRENT_BINARY_DIR}/test-disk-faults)
    set_tests_properties(app.run.disk_faults PROPERTIES SKIP_RETURN_CODE 77)
    add_test(NAME app.run.faults
             COMMAND bash ${app_tests}/faults.sh $<TARGET_FILE:polydem-run> ${CMAKE_CURRENT_BINARY_DIR}/test-faults)
    add_test(NAME app.sweep
             COMMAND bash ${app_tests}/sweep.sh $<TARGET_FILE:polydem-sweep> ${app_tests}/sweep
                     ${CMAKE_CURRENT_BINARY_DIR}/test-sweep)
    add_test(NAME app.example COMMAND polydem-example)
    # The README's example, compiled and run so that it cannot rot: the code
    # between its markers is extracted at configure time (README.md is a
    # configure dependency) and written only when it changed.
    set(readme ${PROJECT_SOURCE_DIR}/README.md)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${readme})
    file(READ ${readme} readme_text)
    string(FIND "${readme_text}" "<!-- readme-example: begin -->" example_begin)
    string(FIND "${readme_text}" "<!-- readme-example: end -->" example_end)
    if(example_begin EQUAL -1 OR example_end EQUAL -1)
      message(FATAL_ERROR "README.md: the markers around the example program are missing")
    endif()
    math(EXPR example_length "${example_end} - ${example_begin}")
    string(SUBSTRING "${readme_text}" ${example_begin} ${example_length} example_code)
    string(REGEX REPLACE "^<!-- readme-example: begin -->[ \n]*```cpp\n" "" example_code "${example_code}")
    string(REGEX REPLACE "```[ \n]*$" "" example_code "${example_code}")
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp.new "${example_code}")
    configure_file(${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp.new ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp COPYONLY)
    add_executable(readme_example ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
    target_link_libraries(readme_example PRIVATE polydem::polydem polydem_warnings)
    add_test(NAME app.readme_example COMMAND bash ${app_tests}/readme_example.sh $<TARGET_FILE:readme_example>)
    add_test(NAME app.run.chained
             COMMAND bash ${app_tests}/chained_run.sh $<TARGET_FILE:polydem-run>
                     ${PROJECT_SOURCE_DIR}/data/scenes/quick.toml ${CMAKE_CURRENT_BINARY_DIR}/test-chained)
    add_test(NAME app.restitution.tables
             COMMAND bash ${app_tests}/restitution_tables.sh $<TARGET_FILE:polydem-restitution>
                     ${CMAKE_CURRENT_BINARY_DIR}/test-restitution-tables)
    # The paper's claims on synthetic ensembles (a unit test of apps/sweep/claims.cpp).
    add_executable(test_apps_claims ${app_tests}/test_claims.cpp sweep/claims.cpp sweep/ensemble.cpp)
    target_link_libraries(test_apps_claims PRIVATE polydem_run_driver polydem::analysis polydem_test_main polydem_warnings)
    add_test(NAME unit.apps.claims COMMAND test_apps_claims)
    set_tests_properties(unit.apps.claims PROPERTIES LABELS unit TIMEOUT ${polydem_unit_timeout})
    if(POLYDEM_HAVE_PARALLEL)
      add_test(NAME mpi.run.ranks
               COMMAND bash ${app_tests}/ranks_run.sh $<TARGET_FILE:polydem-run> ${MPIEXEC_EXECUTABLE}
                       ${PROJECT_SOURCE_DIR}/data/scenes/quick.toml ${CMAKE_CURRENT_BINARY_DIR}/test-ranks)
      # 32 s idle; beside two busy programs on the 2 cores 276-408 s (six loaded suite
      # runs, 2026-12-24), every step's waits then costing about half a millisecond.
      math(EXPR polydem_ranks_run_timeout "1200 * ${POLYDEM_TIME_FACTOR}")
      set_tests_properties(mpi.run.ranks PROPERTIES LABELS mpi TIMEOUT ${polydem_ranks_run_timeout}
        ENVIRONMENT "OMPI_MCA_mpi_yield_when_idle=1")
    endif()
    set_tests_properties(app.example app.readme_example app.run.chained app.restitution.tables app.sweep app.run.quick app.run.disk_faults app.run.faults app.bad_command_lines app.run.kill_and_resume PROPERTIES LABELS app TIMEOUT ${polydem_app_timeout})
  endif()
endif()

if(POLYDEM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  find_package(box2d 2.4 REQUIRED)
  add_executable(bench_overlap bench/bench_overlap.cpp)
  target_link_libraries(bench_overlap PRIVATE polydem::polydem benchmark::benchmark box2d::box2d polydem_warnings)
  find_package(Threads REQUIRED)
  add_executable(bench_gas bench/bench_gas.cpp)
  target_link_libraries(bench_gas PRIVATE polydem::polydem Threads::Threads polydem_warnings)
  add_executable(bench_cooling bench/bench_cooling.cpp)
  target_link_libraries(bench_cooling PRIVATE polydem::polydem polydem_warnings)
  add_executable(bench_lasting bench/bench_lasting.cpp)
  target_link_libraries(bench_lasting PRIVATE polydem::polydem polydem_warnings)
  add_executable(bench_kernels bench/bench_kernels.cpp)
  target_link_libraries(bench_kernels PRIVATE polydem::polydem benchmark::benchmark polydem_warnings)
  set_target_properties(bench_overlap bench_gas bench_cooling bench_lasting bench_kernels PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)
  if(POLYDEM_HAVE_PARALLEL)
    add_executable(bench_ranks bench/bench_ranks.cpp)
    target_link_libraries(bench_ranks PRIVATE polydem::parallel polydem::scene polydem_warnings)
    set_target_properties(bench_ranks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)
  endif()
endif()
