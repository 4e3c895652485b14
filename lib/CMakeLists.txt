# The polydem library: one target, installed with an exported CMake package so
# that another project can find_package(polydem) and link polydem::polydem.
# Sources are listed explicitly (no globbing).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_library(polydem
  polydem/contact/contact_model.cpp
  polydem/contact/law_parameter.cpp
  polydem/core/build_info.cpp
  polydem/core/error.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.cpp
  polydem/core/exact_sum.cpp
  polydem/core/text.cpp
  polydem/exec/executor.cpp
  polydem/exec/team_share.cpp
  polydem/exec/thread_pool.cpp
  polydem/geometry/clip.cpp
  polydem/geometry/overlap_disc.cpp
  polydem/geometry/overlap_polygon_polygon.cpp
  polydem/geometry/separation.cpp
  polydem/geometry/overlap_wall.cpp
  polydem/geometry/polygon.cpp
  polydem/geometry/shape.cpp
  polydem/geometry/shapes.cpp
  polydem/geometry/voronoi.cpp
  polydem/integrate/integrator.cpp
  polydem/integrate/time_step.cpp
  polydem/neighbor/pair_list.cpp
  polydem/observe/clusters.cpp
  polydem/observe/contacts.cpp
  polydem/observe/fields.cpp
  polydem/observe/speeds.cpp
  polydem/observe/structure.cpp
  polydem/scene/scene.cpp
  polydem/scene/state_file.cpp
  polydem/simulation/impact.cpp
  polydem/simulation/initial_state.cpp
  polydem/simulation/presets.cpp
  polydem/simulation/state_hash.cpp
  polydem/simulation/activity.cpp
  polydem/simulation/activity_halo.cpp
  polydem/simulation/contact_pass.cpp
  polydem/simulation/guards.cpp
  polydem/simulation/step.cpp
  polydem/simulation/system.cpp
  polydem/simulation/system_state.cpp
  polydem/simulation/transfer.cpp
  polydem/state/box.cpp
  polydem/state/particles.cpp
)
add_library(polydem::polydem ALIAS polydem)
# The commit this build comes from, looked up at every build (the file is
# rewritten only when it changes): polydem::build_info().
add_custom_target(polydem_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.cpp
  COMMENT "polydem: the source tree's commit"
  VERBATIM)
add_dependencies(polydem polydem_build_commit)
set(polydem_build_type "${CMAKE_BUILD_TYPE}")
if(polydem_build_type STREQUAL "")
  set(polydem_build_type "no build type")
endif()
set_source_files_properties(polydem/core/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "POLYDEM_VERSION=\"${PROJECT_VERSION}\";POLYDEM_BUILD_TYPE=\"${polydem_build_type}\";POLYDEM_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\"")
set_target_properties(polydem PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME polydem)
target_compile_features(polydem PUBLIC cxx_std_20)
target_include_directories(polydem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(polydem PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:polydem_warnings>)
# The team's threads are the library's own (std::thread, exec/thread_pool).
find_package(Threads REQUIRED)
target_link_libraries(polydem PUBLIC Threads::Threads)

# polydem::scene: scene files (TOML through toml11, header-only, used in the
# .cpp only, so consumers of the installed library need no toml11).
find_path(TOML11_INCLUDE_DIR toml.hpp PATH_SUFFIXES toml11)
if(NOT TOML11_INCLUDE_DIR)
  message(FATAL_ERROR "toml11 not found: install the Debian package libtoml11-dev")
endif()
add_library(polydem_scene polydem/scene/scene_file.cpp polydem/scene/scene_writer.cpp polydem/scene/toml_text.cpp)
add_library(polydem::scene ALIAS polydem_scene)
set_target_properties(polydem_scene PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME scene)
target_include_directories(polydem_scene SYSTEM PRIVATE ${TOML11_INCLUDE_DIR})
target_link_libraries(polydem_scene PUBLIC polydem PRIVATE $<BUILD_INTERFACE:polydem_warnings>)

# polydem::analysis: fits of cooling curves (GSL, used in the .cpp only).
find_package(GSL REQUIRED)
add_library(polydem_analysis polydem/analysis/decay_fit.cpp)
add_library(polydem::analysis ALIAS polydem_analysis)
set_target_properties(polydem_analysis PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME analysis)
target_link_libraries(polydem_analysis PUBLIC polydem PRIVATE GSL::gsl $<BUILD_INTERFACE:polydem_warnings>)

# polydem::parallel: one system spread over MPI ranks (Open MPI and Zoltan,
# Debian's libopenmpi-dev and libtrilinos-zoltan-dev; built when both are
# found and POLYDEM_MPI is on). Installed with the rest: a consumer asks
# for it with find_package(polydem COMPONENTS parallel).
set(POLYDEM_HAVE_PARALLEL OFF PARENT_SCOPE)
if(POLYDEM_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  # Zoltan's own CMake package names Scotch's development files, which the
  # library does not need at link time: its header and library directly.
  find_path(ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos)
  find_library(ZOLTAN_LIBRARY NAMES trilinos_zoltan zoltan)
  if(MPI_CXX_FOUND AND ZOLTAN_INCLUDE_DIR AND ZOLTAN_LIBRARY)
    add_library(polydem_parallel polydem/parallel/partition.cpp polydem/parallel/domain.cpp
                polydem/parallel/domain_system.cpp polydem/parallel/domain_observe.cpp)
    add_library(polydem::parallel ALIAS polydem_parallel)
    set_target_properties(polydem_parallel PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME parallel)
    target_include_directories(polydem_parallel SYSTEM PRIVATE ${ZOLTAN_INCLUDE_DIR})
    target_link_libraries(polydem_parallel PUBLIC polydem MPI::MPI_CXX PRIVATE ${ZOLTAN_LIBRARY}
                          $<BUILD_INTERFACE:polydem_warnings>)
    set(POLYDEM_HAVE_PARALLEL ON PARENT_SCOPE)
    message(STATUS "polydem::parallel: with MPI and Zoltan (${ZOLTAN_LIBRARY})")
  else()
    message(STATUS "polydem::parallel: not built (needs MPI and Zoltan: libopenmpi-dev, libtrilinos-zoltan-dev)")
  endif()
endif()

set(polydem_installed polydem polydem_scene polydem_analysis)
set(polydem_skip_parallel "")
if(TARGET polydem_parallel)
  list(APPEND polydem_installed polydem_parallel)
  set(POLYDEM_INSTALLS_PARALLEL ON)
else()
  set(polydem_skip_parallel PATTERN "parallel" EXCLUDE)
  set(POLYDEM_INSTALLS_PARALLEL OFF)
endif()
install(TARGETS ${polydem_installed} EXPORT polydemTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY polydem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp"
        PATTERN "toml_text.hpp" EXCLUDE        # internal: needs toml11
        PATTERN "activity_state.hpp" EXCLUDE   # internal: System's private stepper state
        PATTERN "domain_halo.hpp" EXCLUDE      # internal: polydem::parallel's halo (needs its privates)
        PATTERN "wait_slice.hpp" EXCLUDE       # internal: the teams' and ranks' scheduler slice
        ${polydem_skip_parallel})
set(polydem_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/polydem)
install(EXPORT polydemTargets NAMESPACE polydem:: DESTINATION ${polydem_cmake_dir})
configure_package_config_file(cmake/polydemConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/polydemConfig.cmake INSTALL_DESTINATION ${polydem_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/polydemConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/polydemConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/polydemConfigVersion.cmake DESTINATION ${polydem_cmake_dir})
