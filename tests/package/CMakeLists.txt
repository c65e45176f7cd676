# Two consumer projects use dtplan as a user would: one through find_package
# against an installed copy, one through add_subdirectory of the source tree.
set(_install_prefix ${CMAKE_CURRENT_BINARY_DIR}/install)
set(_common_args -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})

add_test(NAME "package: install"
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_install_prefix})
set_tests_properties("package: install" PROPERTIES FIXTURES_SETUP dtplan_installed)

add_test(NAME "package: find_package consumer"
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
    ${CMAKE_CURRENT_SOURCE_DIR}/find_package ${CMAKE_CURRENT_BINARY_DIR}/find_package
    --build-generator ${CMAKE_GENERATOR}
    --build-options ${_common_args} -DCMAKE_PREFIX_PATH=${_install_prefix}
    --test-command consumer)
set_tests_properties("package: find_package consumer" PROPERTIES FIXTURES_REQUIRED dtplan_installed)

add_test(NAME "package: add_subdirectory consumer"
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
    ${CMAKE_CURRENT_SOURCE_DIR}/subdirectory ${CMAKE_CURRENT_BINARY_DIR}/subdirectory
    --build-generator ${CMAKE_GENERATOR}
    --build-options ${_common_args} -DDTPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    --test-command consumer)
