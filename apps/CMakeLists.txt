add_executable(sempp_cli main.cpp commands_physics.cpp commands_run.cpp commands_ensemble.cpp commands_viz.cpp
                         stop_signals.cpp)
set_target_properties(sempp_cli PROPERTIES OUTPUT_NAME sempp RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(sempp_cli PRIVATE sempp sempp_io sempp_viz CLI11::CLI11 nlohmann_json::nlohmann_json)
