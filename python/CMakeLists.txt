# The Python module `facet` (pybind11): _facet, the compiled doors, and the package around it,
# assembled in ${CMAKE_BINARY_DIR}/python (PYTHONPATH=build/release/python), and installed by
#   cmake --install build/release --component python
# into FACET_PYTHON_INSTALL_DIR (default: the interpreter's platlib, /usr/local/lib/python3.11/
# dist-packages for Debian's /usr/bin/python3).
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

pybind11_add_module(facet_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(facet_python PROPERTIES OUTPUT_NAME _facet CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/facet)
target_link_libraries(facet_python PRIVATE facet)

set(FACET_PYTHON_FILES __init__.py _facet.pyi py.typed)
foreach(f IN LISTS FACET_PYTHON_FILES)
  configure_file(facet/${f} ${CMAKE_BINARY_DIR}/python/facet/${f} COPYONLY)
endforeach()

execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE FACET_PYTHON_PLATLIB OUTPUT_STRIP_TRAILING_WHITESPACE)
set(FACET_PYTHON_INSTALL_DIR ${FACET_PYTHON_PLATLIB} CACHE PATH "where `cmake --install --component python` puts the facet package")
install(TARGETS facet_python LIBRARY DESTINATION ${FACET_PYTHON_INSTALL_DIR}/facet COMPONENT python)
list(TRANSFORM FACET_PYTHON_FILES PREPEND facet/)
install(FILES ${FACET_PYTHON_FILES} DESTINATION ${FACET_PYTHON_INSTALL_DIR}/facet COMPONENT python)

# The tests: pytest (Debian's python3-pytest) with the package on PYTHONPATH and the CLI to
# compare against; the tour notebook executed by nbconvert.
if(FACET_BUILD_TESTS)
  set(FACET_PYTEST ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider)
  add_test(NAME python.module COMMAND ${FACET_PYTEST} ${PROJECT_SOURCE_DIR}/tests/python/test_facet.py)
  add_test(NAME python.notebook COMMAND ${FACET_PYTEST} ${PROJECT_SOURCE_DIR}/tests/python/test_notebook.py)
  add_test(NAME python.pip_wheel COMMAND ${FACET_PYTEST} ${PROJECT_SOURCE_DIR}/tests/python/test_pip.py)
  set_tests_properties(python.module python.notebook python.pip_wheel PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FACET_CLI=$<TARGET_FILE:facet_cli>;FACET_BUILD_DIR=${CMAKE_BINARY_DIR}")
endif()
