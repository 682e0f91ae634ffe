# ctest `install_consumer`: installs the build MRPP_BUILD into a fresh prefix, configures and
# builds the consumer project in CONSUMER_SOURCE against it (find_package(mrpp CONFIG) with only
# that prefix to look in), and runs it.
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${MRPP_BUILD} --prefix ${prefix})
foreach(f lib/cmake/mrpp/mrppConfig.cmake lib/cmake/mrpp/mrppConfigVersion.cmake
          include/mrpp/core/version.hpp include/mrpp/map/map.hpp bin/mrpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()
# Internal headers stay out of the installed tree.
file(GLOB_RECURSE internal ${prefix}/include/*/geometry.hpp ${prefix}/include/*/structure.hpp)
if(internal)
  message(FATAL_ERROR "internal headers were installed: ${internal}")
endif()

run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${WORK}/consumer -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run(${CMAKE_COMMAND} --build ${WORK}/consumer)
run(${WORK}/consumer/consumer)
message(STATUS "${last_output}")
if(NOT last_output MATCHES "^mrpp ${EXPECTED_VERSION}: ")
  message(FATAL_ERROR "unexpected consumer output: ${last_output}")
endif()
