find_package(CLI11 REQUIRED)

# The dtplan tool: every examples/cli/cmd_*.cpp registers one subcommand, so a
# new subcommand is a new file and no edit here.
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(dtplan_cli ${_cli_sources})
set_target_properties(dtplan_cli PROPERTIES OUTPUT_NAME dtplan RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(dtplan_cli PRIVATE dtplan::dtplan CLI11::CLI11)
target_compile_options(dtplan_cli PRIVATE -Wall -Wextra)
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
