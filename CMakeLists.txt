cmake_minimum_required(VERSION 3.25)
project(mrpp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MRPP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MRPP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MRPP_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MRPP_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; see scripts/fuzz.sh)" OFF)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
include(GNUInstallDirs)

# Warnings are private to our own targets: consumers of mrpp::core do not inherit them.
add_library(mrpp_warnings INTERFACE)
target_compile_options(mrpp_warnings INTERFACE -Wall -Wextra -Wpedantic)
add_library(mrpp_sanitize INTERFACE)
if(MRPP_SANITIZE)
  target_compile_options(mrpp_sanitize INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(mrpp_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# The replay viewer's page is kept as plain HTML/JS and embedded into the library at build time.
set(MRPP_VIEWER_TEMPLATE ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer/replay_template.html)
set(MRPP_VIEWER_EMBED ${CMAKE_CURRENT_BINARY_DIR}/generated/replay_template.cpp)
add_custom_command(
  OUTPUT ${MRPP_VIEWER_EMBED}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${MRPP_VIEWER_TEMPLATE} -DOUTPUT=${MRPP_VIEWER_EMBED}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${MRPP_VIEWER_TEMPLATE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the replay viewer page")

file(GLOB_RECURSE MRPP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mrpp_core ${MRPP_CORE_SOURCES} ${MRPP_VIEWER_EMBED})
add_library(mrpp::core ALIAS mrpp_core)
# The version is written once, in project() above: the CLI, the Python module and consumers of
# the installed package read it from the generated mrpp/core/version.hpp.
set(MRPP_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
configure_file(cmake/version.hpp.in ${MRPP_GENERATED_INCLUDE}/mrpp/core/version.hpp @ONLY)
set_target_properties(mrpp_core PROPERTIES EXPORT_NAME core)
target_include_directories(mrpp_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<BUILD_INTERFACE:${MRPP_GENERATED_INCLUDE}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Public headers use nlohmann_json (metrics.hpp holds a json); yaml-cpp and fmt stay inside.
target_link_libraries(mrpp_core PUBLIC nlohmann_json::nlohmann_json
                                PRIVATE yaml-cpp fmt::fmt Threads::Threads
                                        $<BUILD_INTERFACE:mrpp_warnings>
                                        $<BUILD_INTERFACE:mrpp_sanitize>)
target_link_options(mrpp_core PUBLIC $<$<BOOL:${MRPP_SANITIZE}>:-fsanitize=address,undefined>)
target_compile_definitions(mrpp_core PRIVATE MRPP_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")

# --- libFuzzer harnesses (scripts/fuzz.sh builds them with clang-14 in build-fuzz/) ------------
# They link only the loaders and what those use (a quicker build; planners and the simulator are
# not fuzzed), instrumented for coverage.
if(MRPP_FUZZ)
  file(GLOB MRPP_FUZZ_LIB_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/src/map/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/routing/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/fleet.cpp)
  add_library(mrpp_fuzz_core STATIC ${MRPP_FUZZ_LIB_SOURCES} ${MRPP_VIEWER_EMBED})
  target_include_directories(mrpp_fuzz_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(mrpp_fuzz_core PUBLIC yaml-cpp nlohmann_json::nlohmann_json fmt::fmt
                                       PRIVATE mrpp_warnings mrpp_sanitize)
  target_compile_options(mrpp_fuzz_core PRIVATE -fsanitize=fuzzer-no-link)
  file(GLOB MRPP_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
  foreach(src ${MRPP_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE mrpp_fuzz_core mrpp_warnings mrpp_sanitize)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

file(GLOB MRPP_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/mrpp/*.cpp)
add_executable(mrpp ${MRPP_APP_SOURCES})
target_link_libraries(mrpp PRIVATE mrpp::core CLI11::CLI11 fmt::fmt mrpp_warnings mrpp_sanitize)

# `cmake --install`: the library, its headers, the CLI and the package config (docs/cmake.md).
include(cmake/install.cmake)

if(MRPP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One test binary per area: tests/<area>/test_*.cpp -> test_<area>.
  file(GLOB MRPP_TEST_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/tests/*)
  foreach(area_dir ${MRPP_TEST_AREAS})
    if(IS_DIRECTORY ${area_dir})
      get_filename_component(area ${area_dir} NAME)
      file(GLOB area_sources CONFIGURE_DEPENDS ${area_dir}/test_*.cpp)
      if(area_sources)
        add_executable(test_${area} ${area_sources})
        target_link_libraries(test_${area} PRIVATE mrpp::core fmt::fmt GTest::gtest
                                                   GTest::gtest_main mrpp_warnings mrpp_sanitize)
        target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
        target_compile_definitions(test_${area} PRIVATE
          MRPP_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
          MRPP_BINARY="$<TARGET_FILE:mrpp>")
        add_dependencies(test_${area} mrpp)
        gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
      endif()
    endif()
  endforeach()

  # --- Replay viewer in a real browser -------------------------------------------------------
  # tests/viewer/browser/run.sh makes a one-hour, 10-robot trace on the Clock House map (with
  # `mrpp simulate`, or a synthetic one while that does not exist), writes its page with
  # `mrpp view` and drives headless Chromium over it (playwright-core, `npm ci` on first run).
  # Needs node, npm and /usr/bin/chromium; without them it is skipped (exit 77), except under CI
  # where it fails. The screenshot lands in the build folder as replay.png.
  add_test(NAME viewer_browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/viewer/browser/run.sh
                   $<TARGET_FILE:mrpp> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(viewer_browser PROPERTIES LABELS browser TIMEOUT 900 SKIP_RETURN_CODE 77)

  # A tiny project outside this tree, built against `cmake --install` of this build with
  # find_package(mrpp CONFIG): the package config, the exported target and the headers work.
  add_test(NAME install_consumer
           COMMAND ${CMAKE_COMMAND} -DMRPP_BUILD=${CMAKE_CURRENT_BINARY_DIR}
                   -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/tests/install
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install-test
                   -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
                   -DEXPECTED_VERSION=${PROJECT_VERSION}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install/run.cmake)
  set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)

  # scripts/scale.sh on its smallest rung only, and its refusals (about a second).
  add_test(NAME scale_script_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/scale_smoke.sh
                   $<TARGET_FILE:mrpp> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(scale_script_smoke PROPERTIES LABELS script TIMEOUT 120)
  # --- end of replay viewer browser test ---------------------------------------------------------
endif()

# The Python module `mrpp` (python/CMakeLists.txt: option MRPP_BUILD_PYTHON, docs/python.md).
add_subdirectory(python)

if(MRPP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB MRPP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
  foreach(src ${MRPP_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE mrpp::core fmt::fmt benchmark::benchmark mrpp_warnings)
    target_compile_definitions(${name} PRIVATE MRPP_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)  # support/
  endforeach()
endif()
