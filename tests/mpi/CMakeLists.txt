# The MPI scale-out (USVTUNE_WITH_MPI; ctest -L mpi): the codec of the
# exchange, then the CLI under mpirun with 1, 2 and 3 ranks. Every mpirun
# test has a timeout, so that a hang fails instead of blocking the CI.
add_executable(cost_breakdown_codec_test cost_breakdown_codec_test.cc)
target_link_libraries(cost_breakdown_codec_test PRIVATE usvtune_mpi GTest::gtest_main)
usvtune_warnings(cost_breakdown_codec_test)
gtest_discover_tests(cost_breakdown_codec_test DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60 LABELS mpi)

if(TARGET usvtune)
  foreach(script tune_ranks tune_edge_sets tune_rank_fails tune_sigint tune_max_time verify_ranks
         bench_ranks verify_shard_ranks)
    add_test(NAME mpi_${script}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh $<TARGET_FILE:usvtune>
                     ${PROJECT_SOURCE_DIR})
    # The mpirun tests share 2 cores: one at a time.
    set_tests_properties(mpi_${script} PROPERTIES TIMEOUT 60 LABELS mpi RUN_SERIAL TRUE)
  endforeach()
endif()
