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
# Every installed header, all in one translation unit (one per header
# took minutes): an installed header that includes one that is not
# installed fails here.
file(GLOB_RECURSE headers RELATIVE ${prefix}/include ${prefix}/include/usvtune/*.h)
set(all_headers ${BUILD_DIR}/package_consumer/all_headers.cc)
file(WRITE ${all_headers} "")
foreach(h ${headers})
  file(APPEND ${all_headers} "#include <${h}>\n")
endforeach()
list(LENGTH headers count)
if(count LESS 30)
  message(FATAL_ERROR "package_consumer: only ${count} headers installed: ${headers}")
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package_consumer -B ${consumer}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DALL_HEADERS=${all_headers}")
run(${CMAKE_COMMAND} --build ${consumer} --parallel 2)
run(${consumer}/consumer)
# The bench's plot script is installed where the installed binary looks.
if(NOT EXISTS ${prefix}/share/usvtune/plot_bench.py OR NOT EXISTS ${prefix}/bin/usvtune)
  message(FATAL_ERROR "package_consumer: bin/usvtune or share/usvtune/plot_bench.py not installed")
endif()
