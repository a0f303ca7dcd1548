# riftlab_app_cli: the command line: every subcommand and its options on one CLI11 app (cli.hpp, one cmd_*.cpp per
# subcommand registering it), the parse main() runs. Kept apart from main.cpp so the option-parser fuzz target parses
# exactly what the binary parses.
add_library(riftlab_app_cli STATIC cli.cpp cmd_demo.cpp cmd_render.cpp cmd_record.cpp cmd_sim.cpp cmd_info.cpp
            cmd_calibrate.cpp cmd_eval_orientation.cpp cmd_eval_prediction.cpp cmd_eval_position.cpp
            cmd_eval_stability.cpp cmd_recover.cpp)
target_include_directories(riftlab_app_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_cli PUBLIC riftlab_app_commands riftlab_app_demo riftlab_app_platform
                      riftlab_app_sources riftlab_app_common riftlab_tracker riftlab_log CLI11::CLI11
                      nlohmann_json::nlohmann_json PRIVATE riftlab_warnings)
target_precompile_headers(riftlab_app_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
