cmake_minimum_required(VERSION 3.20)
project(dtplan VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Decision-theoretic planning with verified safety for human-robot interaction")

# Options default to on only when dtplan is the top-level project, so that a
# user's add_subdirectory(dtplan) builds nothing but the interface target.
set(_dtplan_top OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_dtplan_top ON)
endif()
option(DTPLAN_BUILD_TESTS "Build the dtplan tests" ${_dtplan_top})
option(DTPLAN_BUILD_EXAMPLES "Build the dtplan examples and command-line tool" ${_dtplan_top})
option(DTPLAN_BUILD_BENCHMARKS "Build the dtplan Google Benchmark suites" OFF)
option(DTPLAN_BUILD_PYTHON "Build the Python package (python/: pybind11, numpy)" OFF)
option(DTPLAN_INSTALL "Generate the install target" ${_dtplan_top})
option(DTPLAN_CLI_UNITY_BUILD "Compile the dtplan tool's commands in two unity groups (examples/CMakeLists.txt), not one translation unit each" ON)
option(DTPLAN_WITH_OPENMP "Split the Jacobi sweeps of large models across threads with OpenMP where the compiler has it (the result does not depend on the number of threads)" ON)
option(DTPLAN_WITH_MPI "Build the MPI back end (include/dtplan/distributed/, Open MPI), its tests and the tool's mpirun paths" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)          # header-only parts: Boost.Graph algorithms
find_package(ccd REQUIRED)                  # libccd; exported target is plain `ccd`
find_package(nlohmann_json 3.10 REQUIRED)

add_library(dtplan INTERFACE)
add_library(dtplan::dtplan ALIAS dtplan)
target_compile_features(dtplan INTERFACE cxx_std_20)
target_include_directories(dtplan INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dtplan INTERFACE Eigen3::Eigen Boost::headers ccd nlohmann_json::nlohmann_json)

# Jacobi sweeps over 50,000 states or more (solver/value_iteration.hpp, solver/compact_value_iteration.hpp)
# split the states across threads: each state reads only the previous values, so any thread count gives
# the same bits. A compiler without OpenMP (e.g. clang without libomp) builds them serial.
set(DTPLAN_USES_OPENMP OFF)
if(DTPLAN_WITH_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(dtplan INTERFACE OpenMP::OpenMP_CXX)
    set(DTPLAN_USES_OPENMP ON)
  endif()
endif()

# The MPI room (include/dtplan/distributed/, the only headers that include <mpi.h>): header-only over the
# plain MPI C API; a program that uses it links dtplan::distributed, which brings MPI.
if(DTPLAN_WITH_MPI)
  find_package(MPI 3.0 REQUIRED COMPONENTS CXX)
  add_library(dtplan_distributed INTERFACE)
  add_library(dtplan::distributed ALIAS dtplan_distributed)
  target_link_libraries(dtplan_distributed INTERFACE dtplan::dtplan MPI::MPI_CXX)
  target_compile_definitions(dtplan_distributed INTERFACE DTPLAN_WITH_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

if(DTPLAN_INSTALL)
  install(DIRECTORY include/dtplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS dtplan EXPORT dtplanTargets)
  set(DTPLAN_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/dtplan)
  install(EXPORT dtplanTargets NAMESPACE dtplan:: DESTINATION ${DTPLAN_CMAKE_DIR})
  configure_package_config_file(cmake/dtplanConfig.cmake.in
    ${PROJECT_BINARY_DIR}/dtplanConfig.cmake INSTALL_DESTINATION ${DTPLAN_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/dtplanConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/dtplanConfig.cmake ${PROJECT_BINARY_DIR}/dtplanConfigVersion.cmake
    DESTINATION ${DTPLAN_CMAKE_DIR})
endif()

# Public benchmark models live outside the project (several carry non-commercial
# licenses); tests that need them are reported skipped by ctest when this is empty
# or absent, and fail instead with DTPLAN_REQUIRE_BENCHMARK_DATA (option or
# environment variable; .ci/run turns it on where ../shared is present).
set(_dtplan_default_data "")
if(EXISTS "${PROJECT_SOURCE_DIR}/../shared/benchmarks")
  get_filename_component(_dtplan_default_data "${PROJECT_SOURCE_DIR}/../shared/benchmarks" ABSOLUTE)
endif()
set(DTPLAN_BENCHMARK_DATA "${_dtplan_default_data}" CACHE PATH "Directory of the public benchmark models (shared/benchmarks)")
option(DTPLAN_REQUIRE_BENCHMARK_DATA "Tests fail, rather than skip, when benchmark data they need is missing" OFF)

if(DTPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DTPLAN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DTPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(DTPLAN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
