cmake_minimum_required(VERSION 3.22)
project(polydem VERSION 0.1.0 DESCRIPTION "DEM of 2D granular gases of soft convex polygons" LANGUAGES CXX)

# Options are prefixed so that a parent project can tell them apart.
option(POLYDEM_BUILD_TESTS       "Build the Boost.Test unit tests"                 ON)
option(POLYDEM_BUILD_VALIDATION  "Build the validation cases (Box2D, Boost.Geometry, GSL)" ON)
option(POLYDEM_BUILD_APPS        "Build the command-line programs"                 ON)
option(POLYDEM_BUILD_BENCHMARKS  "Build the Google Benchmark programs"             ON)
option(POLYDEM_WERROR            "Treat compiler warnings as errors"               ON)
option(POLYDEM_MPI               "polydem-sweep runs members on MPI ranks (Open MPI, when found)" ON)
option(POLYDEM_SANITIZE          "AddressSanitizer + UndefinedBehaviorSanitizer on every target" OFF)
option(POLYDEM_FUZZ              "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
option(POLYDEM_PYTHON            "The Python module polydem (pybind11, NumPy), when they are found" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Flags every polydem target gets. -ffp-contract=off: no fused multiply-add
# contraction, so a result does not depend on which instructions the compiler
# picked (same seed, same build, same output).
add_library(polydem_warnings INTERFACE)
target_compile_options(polydem_warnings INTERFACE
  -Wall -Wextra -Wpedantic -ffp-contract=off
  $<$<BOOL:${POLYDEM_WERROR}>:-Werror>)

if(POLYDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Instrumented builds run several times slower, and CI machines are shared:
# every test's time limit is scaled by this factor for them.
if(POLYDEM_SANITIZE)
  set(POLYDEM_TIME_FACTOR 4)
else()
  set(POLYDEM_TIME_FACTOR 1)
endif()
math(EXPR polydem_unit_timeout "120 * ${POLYDEM_TIME_FACTOR}")
# Tests that run teams of threads or several ranks. Five runs in a row of `ctest -LE slow -j2`
# beside two busy one-thread programs on the 2 cores (2026-12-24, 932-1061 s each, all passed):
# the longest of them, unit.simulation.system_activity, took 192-234 s.
math(EXPR polydem_team_timeout "600 * ${POLYDEM_TIME_FACTOR}")
math(EXPR polydem_app_timeout "600 * ${POLYDEM_TIME_FACTOR}")
if(POLYDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "POLYDEM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Everything instrumented for coverage and checked by ASan + UBSan; the
  # fuzz executables add libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(lib)

# The Python module: on when Debian's python3, NumPy and pybind11 are found
# (not in the sanitizer and fuzz builds, whose instrumented library a plain
# Python cannot load). Debian's /usr/bin/python3 is preferred to another
# python3 first on the PATH, since its NumPy and pybind11 are the packages
# .ci/install-deps installs.
set(POLYDEM_HAVE_PYTHON OFF)
if(POLYDEM_PYTHON AND NOT POLYDEM_SANITIZE AND NOT POLYDEM_FUZZ)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND AND Python3_NumPy_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    set(POLYDEM_HAVE_PYTHON ON)
    add_subdirectory(lib/python)
    message(STATUS "polydem: the Python module (${Python3_EXECUTABLE}, NumPy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "polydem: without the Python module (needs python3-dev, python3-numpy, pybind11-dev)")
  endif()
endif()

if(POLYDEM_BUILD_TESTS OR POLYDEM_BUILD_VALIDATION)
  enable_testing()
endif()
if(POLYDEM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(POLYDEM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(POLYDEM_BUILD_VALIDATION)
  add_subdirectory(validation)
endif()
if(POLYDEM_BUILD_APPS OR POLYDEM_BUILD_BENCHMARKS)
  add_subdirectory(apps)
endif()

# The API reference (Doxygen, optional): cmake --build build --target docs.
# Fails on any warning, an undocumented public declaration included.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(POLYDEM_DOCS_DIR ${PROJECT_BINARY_DIR}/docs)
  configure_file(docs/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E make_directory ${POLYDEM_DOCS_DIR}
    COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    COMMENT "API reference into ${POLYDEM_DOCS_DIR}/html (warnings: ${POLYDEM_DOCS_DIR}/warnings.txt)"
    VERBATIM)
  if(TARGET docs_python)
    add_dependencies(docs docs_python)
  endif()
endif()
