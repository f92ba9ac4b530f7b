# The Python module `gaitlab` (pybind11): build/python/gaitlab/ holds the package, so
# PYTHONPATH=build/python imports it from the build tree. Built against the system Python
# (/usr/bin/python3, what a fresh Debian 12 has) unless Python_EXECUTABLE is given; skipped, with
# a message, when pybind11 or the Python headers are missing.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
if(NOT Python_Development.Module_FOUND)
  message(STATUS "gaitlab Python module skipped: no Python headers for ${Python_EXECUTABLE} "
                 "(Debian: python3-dev)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "gaitlab Python module skipped: pybind11 not found (Debian: pybind11-dev)")
  return()
endif()
message(STATUS "gaitlab Python module: pybind11 ${pybind11_VERSION}, ${Python_EXECUTABLE}")

# A shared module links the static library, so its objects must be position-independent.
set_target_properties(gaitlab_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(GAITLAB_PY_DIR ${CMAKE_CURRENT_BINARY_DIR}/gaitlab)
# NO_EXTRAS: no LTO (a long serial link against the static library for nothing measurable).
pybind11_add_module(gaitlab_python MODULE NO_EXTRAS module.cpp py_problem.cpp)
target_link_libraries(gaitlab_python PRIVATE gaitlab_lib)
set_target_properties(gaitlab_python PROPERTIES OUTPUT_NAME _gaitlab LIBRARY_OUTPUT_DIRECTORY
                                                                     ${GAITLAB_PY_DIR})

# The pure-Python part of the package, copied next to the module (edits re-copy at build time).
file(GLOB GAITLAB_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gaitlab/*.py)
set(GAITLAB_PY_COPIES)
foreach(src ${GAITLAB_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${GAITLAB_PY_DIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${src}
                     ${GAITLAB_PY_DIR}/${name} DEPENDS ${src} VERBATIM)
  list(APPEND GAITLAB_PY_COPIES ${GAITLAB_PY_DIR}/${name})
endforeach()
add_custom_target(gaitlab_python_files ALL DEPENDS ${GAITLAB_PY_COPIES})
add_dependencies(gaitlab_python gaitlab_python_files)

# pytest tests (python/tests), run by ctest with the build tree's package and CLI. Their own
# temporary folder: pytest prunes old /tmp/pytest-of-<user>/ folders at start, so concurrent
# sessions of one user there could delete each other's.
add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -rfE -p no:cacheprovider
                                    --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-tmp
                                    ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(
  python.pytest
  PROPERTIES ENVIRONMENT
             "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};GAITLAB_BINARY=$<TARGET_FILE:gaitlab>;GAITLAB_SOURCE_DIR=${CMAKE_SOURCE_DIR};GAITLAB_BUILD_DIR=${CMAKE_BINARY_DIR}"
             TIMEOUT 900)

# Installed the Debian way: PREFIX/lib/python3/dist-packages/gaitlab (override with
# GAITLAB_PYTHON_INSTALL_DIR).
set(GAITLAB_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
                                                             "Install folder of the gaitlab package, under the prefix")
# Component "python": `cmake --install build --component python` installs the package alone.
install(TARGETS gaitlab_python LIBRARY DESTINATION ${GAITLAB_PYTHON_INSTALL_DIR}/gaitlab
        COMPONENT python)
install(FILES ${GAITLAB_PY_SOURCES} DESTINATION ${GAITLAB_PYTHON_INSTALL_DIR}/gaitlab
        COMPONENT python)
