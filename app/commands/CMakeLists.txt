# riftlab_app_commands: the subcommands' bodies, one file each (demo, render, record, sim, info, calibrate, recover,
# eval orientation | prediction | position | stability), run with their options struct. The command line that fills
# the options is app/cli.
add_library(riftlab_app_commands STATIC demo.cpp render.cpp record.cpp sim.cpp info.cpp calibrate.cpp recover.cpp
            eval_orientation.cpp eval_position.cpp eval_prediction.cpp eval_stability.cpp)
target_include_directories(riftlab_app_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_commands PUBLIC riftlab_app_demo riftlab_app_eval riftlab_app_ui riftlab_app_platform
                      riftlab_app_plot riftlab_app_sources riftlab_app_config riftlab_app_common CLI11::CLI11
                      nlohmann_json::nlohmann_json PRIVATE riftlab_warnings)
# CLI11 and nlohmann/json are header-only and slow to parse: parse them once.
target_precompile_headers(riftlab_app_commands PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
