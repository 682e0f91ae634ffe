# The Python module `mrpp` (docs/python.md): the package python/mrpp/ (pure Python: the API,
# its docstrings and type stubs) around one pybind11 extension, mrpp._core (thin bindings of the
# library). `cmake --build` lays the package out in BUILD/python/mrpp/, so
# `PYTHONPATH=BUILD/python /usr/bin/python3 -c "import mrpp"` works without installing anything.
#
# MRPP_BUILD_PYTHON: AUTO (default) builds it where pybind11 and the Python headers are found,
# ON requires them (scripts/test.sh, so CI cannot skip the Python tests silently), OFF skips it.
# It is built for MRPP_PYTHON, the Debian interpreter, not whatever `python3` is first on PATH.

set(MRPP_BUILD_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set_property(CACHE MRPP_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(MRPP_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")

if(MRPP_BUILD_PYTHON STREQUAL "OFF")
  return()
endif()
if(MRPP_SANITIZE)
  # A sanitized extension only loads into an interpreter started with the sanitizer preloaded.
  if(MRPP_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "MRPP_BUILD_PYTHON=ON does not go with MRPP_SANITIZE=ON")
  endif()
  message(STATUS "Python module: skipped in the sanitizer build")
  return()
endif()

set(Python_EXECUTABLE ${MRPP_PYTHON})
# pybind11 is looked for only once Python is found: it then uses that interpreter (its FindPython
# mode) instead of searching PATH for one of its own.
set(PYBIND11_FINDPYTHON ON)
if(MRPP_BUILD_PYTHON STREQUAL "ON")
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
else()
  find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.10 CONFIG QUIET)
  endif()
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(STATUS "Python module: skipped (needs pybind11-dev and python3-dev for "
                   "${MRPP_PYTHON}; scripts/setup.sh installs them)")
    return()
  endif()
endif()
message(STATUS "Python module: for ${Python_EXECUTABLE} (Python ${Python_VERSION})")

# The extension links the static core, so the core is compiled position-independent. Without
# semantic interposition (nobody replaces the core's functions at load time) the compiler keeps
# inlining and calling them directly, as in a non-PIC build.
set_target_properties(mrpp_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(mrpp_core PRIVATE -fno-semantic-interposition)

set(MRPP_PYTHON_TREE ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(mrpp_python_core MODULE NO_EXTRAS src/core_module.cpp)
set_target_properties(mrpp_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY
                                                  ${MRPP_PYTHON_TREE}/mrpp)
target_link_libraries(mrpp_python_core PRIVATE mrpp::core fmt::fmt mrpp_warnings)

# The pure-Python part of the package, copied beside the extension (re-copied when it changes).
file(GLOB MRPP_PYTHON_PACKAGE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mrpp/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/mrpp/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/mrpp/py.typed)
foreach(f ${MRPP_PYTHON_PACKAGE_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${MRPP_PYTHON_TREE}/mrpp/${name} COPYONLY)
endforeach()

if(MRPP_BUILD_TESTS)
  # The tests check every trace they make with the independent validator of the C++ tests
  # (tests/support/trace_validator.hpp), bound as a test-only module outside the package.
  pybind11_add_module(mrpp_python_trace_check MODULE NO_EXTRAS tests/trace_check_module.cpp)
  set_target_properties(mrpp_python_trace_check PROPERTIES OUTPUT_NAME mrpp_trace_check
                                                           LIBRARY_OUTPUT_DIRECTORY
                                                           ${MRPP_PYTHON_TREE}/testing)
  target_include_directories(mrpp_python_trace_check PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(mrpp_python_trace_check PRIVATE nlohmann_json::nlohmann_json
                                                        mrpp_warnings)

  # One ctest entry per test file, label `python`, run by the Debian interpreter's pytest.
  file(GLOB MRPP_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${MRPP_PYTHON_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(
      python_${name}
      PROPERTIES LABELS python TIMEOUT 900
                 ENVIRONMENT
                 "PYTHONPATH=${MRPP_PYTHON_TREE}:${MRPP_PYTHON_TREE}/testing;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;MRPP_BINARY=$<TARGET_FILE:mrpp>;MRPP_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endforeach()
endif()
