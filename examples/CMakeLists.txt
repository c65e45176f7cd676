find_package(CLI11 REQUIRED)

# The dtplan tool: every examples/cli/cmd_*.cpp registers one subcommand, so a
# new subcommand is a new file and no edit here.
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(dtplan_cli ${_cli_sources})
set_target_properties(dtplan_cli PROPERTIES OUTPUT_NAME dtplan RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(dtplan_cli PRIVATE dtplan::dtplan CLI11::CLI11)
target_compile_options(dtplan_cli PRIVATE -Wall -Wextra)
# libstdc++ and libgcc linked into the tool, not loaded as shared libraries: the process then
# neither maps libstdc++.so (its dynamic symbol tables and relocations alone are ~0.6 MB
# resident at start-up) nor resolves its symbols, and the tool's baseline (peak RSS of
# `dtplan --help`) drops by ~0.7 MB (benchmarks/results/2026-12-23/cli_rss/README.txt). With
# --gc-sections the linker drops the parts of libstdc++.a the tool does not use (text 5.0 ->
# 4.4 MB), and what start-up touches lies closer: a further ~0.4 MB (no gain without the static
# runtime, nor from -ffunction-sections on the tool's own code, so neither is used). The
# library is header-only and the tool passes no C++ object across a shared library, so nothing
# depends on one shared runtime; except with MPI (Open MPI's libraries may bring libstdc++.so
# back, two runtimes in one process) and the sanitizers (their runtimes expect the shared one).
option(DTPLAN_CLI_STATIC_RUNTIME "Link the dtplan tool with -static-libstdc++ -static-libgcc (a lower baseline memory)" ON)
if(DTPLAN_CLI_STATIC_RUNTIME AND NOT DTPLAN_WITH_MPI AND NOT APPLE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang"
   AND NOT "${CMAKE_CXX_FLAGS} ${CMAKE_EXE_LINKER_FLAGS}" MATCHES "-fsanitize")
  target_link_options(dtplan_cli PRIVATE -static-libstdc++ -static-libgcc -Wl,--gc-sections)
endif()
# Unity groups: the commands of a group instantiate much the same library (the model readers
# and writers, the checker, the solvers, CLI11), which a translation unit per command parsed
# and compiled at -O3 once per command. One translation unit per group does it once per
# group. Two groups of about the same cost, so that two cores build the tool in the time of
# one: "tasks", the commands that compose catch tasks (one instantiation of the pipeline per
# task type), and "models", the commands on model files. A command file in no group builds on
# its own, as does every file with -DDTPLAN_CLI_UNITY_BUILD=OFF.
if(DTPLAN_CLI_UNITY_BUILD)
  set_target_properties(dtplan_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set(_cli_group_tasks cmd_catch.cpp cmd_generate.cpp cmd_simulate_task.cpp)
  set(_cli_group_models main.cpp cmd_arm.cpp cmd_check.cpp cmd_convert.cpp cmd_counterexample.cpp cmd_info.cpp
                        cmd_policy_verify.cpp cmd_simulate.cpp cmd_solve.cpp solve_pomdp.cpp)
  foreach(group IN ITEMS tasks models)
    foreach(file IN LISTS _cli_group_${group})
      set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cli/${file} PROPERTIES UNITY_GROUP ${group})
    endforeach()
  endforeach()
endif()
# With DTPLAN_WITH_MPI, `mpirun -np K dtplan solve|check ...` runs the distributed solvers (mpi_cli.hpp).
if(DTPLAN_WITH_MPI)
  target_link_libraries(dtplan_cli PRIVATE dtplan::distributed)
endif()
if(DTPLAN_INSTALL)
  install(TARGETS dtplan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Further example programs: each examples/<name>/ with a CMakeLists.txt joins the build.
file(GLOB _example_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS _example_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
