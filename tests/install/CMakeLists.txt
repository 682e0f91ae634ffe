# A project outside the mrpp tree that uses the installed package the way a user would
# (run by tests/install/run.cmake, ctest label `install`).
cmake_minimum_required(VERSION 3.25)
project(mrpp_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mrpp 0.1 CONFIG REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE mrpp::core)
# What the package says its version is, to compare with the version header it installed.
target_compile_definitions(consumer PRIVATE PACKAGE_VERSION="${mrpp_VERSION}")
