# The MPI back end's tests: one executable (one translation unit, its own main with MPI), run by ctest under
# mpirun with 1, 2 and 4 ranks (--oversubscribe: more ranks than cores), one ctest test per test suite and rank
# count. CI runs as root, which Open MPI refuses unless told otherwise (the two OMPI_ALLOW_* variables).
add_executable(test_distributed distributed.cpp)
target_link_libraries(test_distributed PRIVATE dtplan::distributed doctest::doctest)
target_compile_definitions(test_distributed PRIVATE
  DTPLAN_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  DTPLAN_BENCHMARK_DATA="${DTPLAN_BENCHMARK_DATA}"
  DTPLAN_REQUIRE_BENCHMARK_DATA_DEFAULT=$<BOOL:${DTPLAN_REQUIRE_BENCHMARK_DATA}>)
target_compile_options(test_distributed PRIVATE -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-restrict>)

set(_dtplan_mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
# Open MPI refuses more ranks than cores without --oversubscribe (the 4-rank runs on a 2-core machine).
execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _dtplan_mpiexec_version ERROR_QUIET)
set(_dtplan_oversubscribe "")
if(_dtplan_mpiexec_version MATCHES "Open MPI|OpenRTE")
  set(_dtplan_oversubscribe --oversubscribe)
endif()
foreach(ranks 1 2 4)
  foreach(suite solve check)
    add_test(NAME "distributed: ${suite} on ${ranks} ranks"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${_dtplan_oversubscribe} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:test_distributed> --test-suite=${suite} ${MPIEXEC_POSTFLAGS})
    set_tests_properties("distributed: ${suite} on ${ranks} ranks" PROPERTIES
      SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT "${_dtplan_mpi_env}" PROCESSORS ${ranks})
  endforeach()
endforeach()

# A rank that fails while the others wait in a collective ends the whole job (MPI_Abort, exit status 2), never hangs.
add_test(NAME "distributed: a failure on one of 2 ranks aborts all"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/abort.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:test_distributed>)
set_tests_properties("distributed: a failure on one of 2 ranks aborts all" PROPERTIES
  TIMEOUT 120 ENVIRONMENT "${_dtplan_mpi_env}" PROCESSORS 2)

# The tool under mpirun: the same JSON as one process (tests/distributed/cli_mpi.sh).
if(DTPLAN_BUILD_EXAMPLES)
  foreach(ranks 1 2 4)
    add_test(NAME "distributed: dtplan solve and check on ${ranks} ranks"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_mpi.sh $<TARGET_FILE:dtplan_cli> ${ranks}
                     ${MPIEXEC_EXECUTABLE})
    set_tests_properties("distributed: dtplan solve and check on ${ranks} ranks" PROPERTIES
      SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT "${_dtplan_mpi_env}" PROCESSORS ${ranks})
  endforeach()
endif()
