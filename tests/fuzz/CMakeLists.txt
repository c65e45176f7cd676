# libFuzzer targets for the file readers (clang, -fsanitize=fuzzer,address,undefined): the "fuzz" preset.
#   cmake --preset fuzz && cmake --build build/io-fuzz --target fuzz_cassandra fuzz_pomdpx
#   build/io-fuzz/tests/fuzz/fuzz_cassandra -dict=tests/fuzz/cassandra.dict CORPUS tests/data tests/data/bad
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DTPLAN_BUILD_FUZZERS needs clang (libFuzzer); configure with the 'fuzz' preset")
endif()
file(GLOB _fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source IN LISTS _fuzz_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE dtplan::dtplan)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
