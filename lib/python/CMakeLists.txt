# The Python module `polydem` (pybind11): lib/python/module.cpp builds
# polydem._polydem, polydem/__init__.py wraps it. Importable from the build
# tree (build/python, the tests' PYTHONPATH); `cmake --install` puts the
# package into POLYDEM_PYTHON_INSTALL_DIR.
pybind11_add_module(_polydem NO_EXTRAS module.cpp)
target_link_libraries(_polydem PRIVATE polydem::polydem polydem::scene polydem::analysis polydem_warnings)
set(polydem_python_dir ${PROJECT_BINARY_DIR}/python/polydem)
set_target_properties(_polydem PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${polydem_python_dir})
configure_file(polydem/__init__.py ${polydem_python_dir}/__init__.py COPYONLY)
configure_file(polydem/run.py ${polydem_python_dir}/run.py COPYONLY)
configure_file(polydem/parallel.py ${polydem_python_dir}/parallel.py COPYONLY)
# Debian's python3 looks in PREFIX/lib/python3.X/dist-packages for PREFIX = /usr/local.
set(POLYDEM_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "where cmake --install puts the Python package polydem (relative to the prefix)")
install(TARGETS _polydem LIBRARY DESTINATION ${POLYDEM_PYTHON_INSTALL_DIR}/polydem)
install(FILES polydem/__init__.py polydem/run.py polydem/parallel.py DESTINATION ${POLYDEM_PYTHON_INSTALL_DIR}/polydem)

# The module's reference, from its docstrings (pydoc), built with the docs
# target into build/docs/python/.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/docs/python)
add_custom_target(docs_python
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
          ${Python3_EXECUTABLE} -m pydoc -w polydem polydem._polydem
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/docs/python
  DEPENDS _polydem
  COMMENT "The Python module's reference into ${PROJECT_BINARY_DIR}/docs/python (pydoc)"
  VERBATIM)

# polydem.parallel (lib/python/parallel.cpp): one System over the ranks of an
# mpi4py communicator, when polydem::parallel and mpi4py are both here.
set(POLYDEM_HAVE_PYTHON_PARALLEL OFF PARENT_SCOPE)
if(TARGET polydem_parallel)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import mpi4py; print(mpi4py.get_include())"
                  OUTPUT_VARIABLE polydem_mpi4py_include OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0 AND EXISTS ${polydem_mpi4py_include}/mpi4py/mpi4py.h)
    pybind11_add_module(_parallel NO_EXTRAS parallel.cpp)
    target_include_directories(_parallel SYSTEM PRIVATE ${polydem_mpi4py_include})
    target_link_libraries(_parallel PRIVATE polydem::parallel polydem::scene polydem_warnings)
    set_target_properties(_parallel PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${polydem_python_dir})
    install(TARGETS _parallel LIBRARY DESTINATION ${POLYDEM_PYTHON_INSTALL_DIR}/polydem)
    set(POLYDEM_HAVE_PYTHON_PARALLEL ON PARENT_SCOPE)
    message(STATUS "polydem.parallel (Python): with mpi4py (${polydem_mpi4py_include})")
  else()
    message(STATUS "polydem.parallel (Python): not built (needs mpi4py: python3-mpi4py)")
  endif()
endif()
