# icub_reach: the reachable part of a workspace box for the iCub right arm, and the
# robot-human arm distance along the paper's ball trajectory.
add_executable(icub_reach main.cpp)
target_link_libraries(icub_reach PRIVATE dtplan::dtplan)
target_compile_options(icub_reach PRIVATE -Wall -Wextra)
set_target_properties(icub_reach PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
