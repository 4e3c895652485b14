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
# Debian's python3 looks in PREFIX/lib/python3.X/dist-packages for PREFIX = /usr/local.
set(POLYDEM_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "where cmake --install puts the Python package polydem (relative to the prefix)")
install(TARGETS _polydem LIBRARY DESTINATION ${POLYDEM_PYTHON_INSTALL_DIR}/polydem)
install(FILES polydem/__init__.py polydem/run.py DESTINATION ${POLYDEM_PYTHON_INSTALL_DIR}/polydem)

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
