# The Python package `dtplan` (DTPLAN_BUILD_PYTHON): the extension dtplan._dtplan (pybind11) and
# the pure-Python files of python/dtplan/, assembled in ${CMAKE_CURRENT_BINARY_DIR} so that
# PYTHONPATH=<build>/python imports it; the pytest suite runs as one ctest test.
# Debian's interpreter is the default: the python3 first on PATH may lack numpy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(_package_dir ${CMAKE_CURRENT_BINARY_DIR}/dtplan)
pybind11_add_module(dtplan_python MODULE NO_EXTRAS
  src/module.cpp src/models.cpp src/solve.cpp src/verify.cpp src/task.cpp)
target_link_libraries(dtplan_python PRIVATE dtplan::dtplan)
target_compile_options(dtplan_python PRIVATE -Wall -Wextra)
set_target_properties(dtplan_python PROPERTIES OUTPUT_NAME _dtplan LIBRARY_OUTPUT_DIRECTORY ${_package_dir}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The pure-Python files and stubs, copied beside the extension.
file(GLOB _py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtplan/*.py ${CMAKE_CURRENT_SOURCE_DIR}/dtplan/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/dtplan/py.typed)
set(_copied)
foreach(f IN LISTS _py_files)
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${_package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${_package_dir}/${name}
                     DEPENDS ${f} COMMENT "dtplan python: ${name}")
  list(APPEND _copied ${_package_dir}/${name})
endforeach()
add_custom_target(dtplan_python_files ALL DEPENDS ${_copied})
add_dependencies(dtplan_python dtplan_python_files)

if(DTPLAN_BUILD_TESTS)
  set(_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "DTPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
           "DTPLAN_BENCHMARK_DATA=${DTPLAN_BENCHMARK_DATA}")
  if(TARGET dtplan_cli)
    list(APPEND _env "DTPLAN_CLI=$<TARGET_FILE:dtplan_cli>")
  endif()
  if(DTPLAN_REQUIRE_BENCHMARK_DATA)
    list(APPEND _env "DTPLAN_REQUIRE_BENCHMARK_DATA=1")
  endif()
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # An environment variable set for ctest (DTPLAN_REQUIRE_BENCHMARK_DATA=1 from .ci/run) reaches pytest as well.
  set_tests_properties(python_pytest PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 600)
endif()
