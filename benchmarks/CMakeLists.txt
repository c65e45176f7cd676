find_package(benchmark REQUIRED)

# One Google Benchmark executable per suite: benchmarks/<suite>.cpp -> bench_<suite>.
file(GLOB _suites CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS _suites)
  get_filename_component(suite ${source} NAME_WE)
  if(suite STREQUAL "paper_tables")
    add_executable(paper_tables ${source})
    target_link_libraries(paper_tables PRIVATE dtplan::dtplan)
    continue()
  endif()
  add_executable(bench_${suite} ${source})
  target_link_libraries(bench_${suite} PRIVATE dtplan::dtplan benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(bench_${suite} PRIVATE DTPLAN_BENCHMARK_DATA="${DTPLAN_BENCHMARK_DATA}")
endforeach()

# The MDP suite once more with OpenMP, for the parallel Jacobi sweep's speed-up (same source, same run order).
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  add_executable(bench_mdp_openmp ${CMAKE_CURRENT_SOURCE_DIR}/mdp.cpp)
  target_link_libraries(bench_mdp_openmp PRIVATE dtplan::dtplan benchmark::benchmark benchmark::benchmark_main
                                                 OpenMP::OpenMP_CXX)
endif()

# The MPI back end's scaling runs (benchmarks/distributed/README.md): a plain program run under mpirun.
if(DTPLAN_WITH_MPI)
  add_executable(mpi_scaling ${CMAKE_CURRENT_SOURCE_DIR}/distributed/mpi_scaling.cpp)
  target_link_libraries(mpi_scaling PRIVATE dtplan::distributed)
endif()

# Writes the random MDPs of benchmarks/mdp.cpp as AI-Toolbox's text, for benchmarks/sweep_vs_aitoolbox.sh.
add_executable(write_random_mdp ${CMAKE_CURRENT_SOURCE_DIR}/tools/write_random_mdp.cpp)
target_link_libraries(write_random_mdp PRIVATE dtplan::dtplan)
