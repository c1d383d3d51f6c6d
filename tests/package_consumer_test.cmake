# ctest -P script: installs the build tree into a prefix inside it, then
# configures, builds and runs tests/package_consumer against that prefix
# with find_package(usvtune). Inputs: BUILD_DIR, SOURCE_DIR, CXX_FLAGS.
set(prefix ${BUILD_DIR}/package_consumer/prefix)
set(consumer ${BUILD_DIR}/package_consumer/build)
file(REMOVE_RECURSE ${BUILD_DIR}/package_consumer)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "package_consumer: failed (${rc}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package_consumer -B ${consumer}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
run(${CMAKE_COMMAND} --build ${consumer})
run(${consumer}/consumer)
# The bench's plot script is installed where the installed binary looks.
if(NOT EXISTS ${prefix}/share/usvtune/plot_bench.py OR NOT EXISTS ${prefix}/bin/usvtune)
  message(FATAL_ERROR "package_consumer: bin/usvtune or share/usvtune/plot_bench.py not installed")
endif()
