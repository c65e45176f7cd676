find_package(doctest REQUIRED)
include(doctest)

# One test executable per group of rooms: template-heavy suites compile slowly,
# so each group is one binary and every source file in tests/<group>/ joins it.
# Adding a test file needs no CMake edit.
add_library(dtplan_test_main STATIC test_main.cpp)
target_link_libraries(dtplan_test_main PUBLIC dtplan::dtplan doctest::doctest)
target_compile_definitions(dtplan_test_main PUBLIC
  DTPLAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  DTPLAN_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# Only test_main.cpp sees where the benchmark data is and whether its absence fails the tests instead of
# skipping them (the environment variable DTPLAN_REQUIRE_BENCHMARK_DATA overrides the option at run time).
target_compile_definitions(dtplan_test_main PRIVATE
  DTPLAN_BENCHMARK_DATA="${DTPLAN_BENCHMARK_DATA}"
  DTPLAN_REQUIRE_BENCHMARK_DATA_DEFAULT=$<BOOL:${DTPLAN_REQUIRE_BENCHMARK_DATA}>)
target_compile_options(dtplan_test_main PUBLIC -Wall -Wextra -Wpedantic)

set(DTPLAN_TEST_GROUPS core io solver pomdp verify synthesis robot task sim)
foreach(group IN LISTS DTPLAN_TEST_GROUPS)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${group}/*.cpp)
  if(_sources)
    add_executable(test_${group} ${_sources})
    target_link_libraries(test_${group} PRIVATE dtplan_test_main)
    # One ctest test per test case; a skipped test case exits 77 (tests/test_main.cpp), shown as skipped. A ';'
    # in a test case name would split it into two ctest tests matching nothing (test_main.cpp fails those).
    doctest_discover_tests(test_${group} TEST_PREFIX "${group}: " WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
      PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endforeach()

# Every public header compiles on its own: one translation unit per header.
file(GLOB_RECURSE _headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/include/dtplan/*.hpp)
set(_header_sources "")
foreach(header IN LISTS _headers)
  if(header MATCHES "/detail/")
    continue()
  endif()
  # The MPI room compiles only where MPI is (DTPLAN_WITH_MPI).
  if(NOT DTPLAN_WITH_MPI AND (header MATCHES "^dtplan/distributed/" OR header STREQUAL "dtplan/distributed.hpp"))
    continue()
  endif()
  string(MAKE_C_IDENTIFIER "${header}" _id)
  set(_tu ${CMAKE_CURRENT_BINARY_DIR}/headers/${_id}.cpp)
  file(CONFIGURE OUTPUT ${_tu} CONTENT "#include <${header}>\n#include <${header}>  // include guard\n")
  list(APPEND _header_sources ${_tu})
endforeach()
list(LENGTH _header_sources _header_count)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/headers/main.cpp CONTENT
  "#include <cstdio>\nint main() { std::puts(\"${_header_count} public headers each compiled alone\"); }\n")
add_executable(test_headers ${_header_sources} ${CMAKE_CURRENT_BINARY_DIR}/headers/main.cpp)
target_link_libraries(test_headers PRIVATE dtplan::dtplan $<$<BOOL:${DTPLAN_WITH_MPI}>:dtplan::distributed>)
target_compile_options(test_headers PRIVATE -O0 -Wall -Wextra)
add_test(NAME "headers: each public header compiles alone" COMMAND test_headers)

add_subdirectory(package)

# The MPI back end: one test executable (tests/distributed/), each run under mpirun with 1, 2 and 4 ranks.
if(DTPLAN_WITH_MPI)
  add_subdirectory(distributed)
endif()

option(DTPLAN_BUILD_FUZZERS "Build the libFuzzer targets of the file readers (clang only)" OFF)
if(DTPLAN_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
