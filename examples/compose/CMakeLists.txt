# compose: the README's example (a task composed from components, planned, checked, simulated).
add_executable(compose main.cpp)
target_link_libraries(compose PRIVATE dtplan::dtplan)
target_compile_options(compose PRIVATE -Wall -Wextra)
set_target_properties(compose PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(DTPLAN_BUILD_TESTS)
  add_test(NAME example_compose COMMAND compose)
  set_tests_properties(example_compose PROPERTIES PASS_REGULAR_EXPRESSION "P\\(F unsafe\\) = 0\\.[0-9]+; simulated: catch rate")
endif()
