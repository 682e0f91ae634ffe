# Installs mrpp::core as a CMake package: another project writes
#   find_package(mrpp 0.1 CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE mrpp::core)
# (docs/cmake.md). The core is a static library, so its private dependencies (yaml-cpp, fmt,
# Threads) are still needed at link time: the config finds them, but they never reach the
# consumer's include path or compile flags.
include(CMakePackageConfigHelpers)

set(MRPP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/mrpp)

install(TARGETS mrpp_core EXPORT mrppTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mrpp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/mrpp ${MRPP_GENERATED_INCLUDE}/mrpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT mrppTargets NAMESPACE mrpp:: DESTINATION ${MRPP_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/mrppConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/generated/mrppConfig.cmake
                              INSTALL_DESTINATION ${MRPP_INSTALL_CMAKEDIR})
# Before 1.0 a minor release may change the API: only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/generated/mrppConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/mrppConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/generated/mrppConfigVersion.cmake
        DESTINATION ${MRPP_INSTALL_CMAKEDIR})
