# riftlab (build/bin/riftlab): the application. Owns the platform (GLFW window | OSMesa), ImGui, the hidapi thread
# (through riftlab_hid) and the config file; the math lives in riftlab_tracker, the drawing in riftlab_render.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# riftlab_app_io: the one rule for output and input files (app/atomic_file.hpp), used by every command, the config
# file and the plots.
add_library(riftlab_app_io STATIC atomic_file.cpp)
target_include_directories(riftlab_app_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_io PUBLIC riftlab_tracker PRIVATE riftlab_warnings)

# riftlab_app_config: the config (config.hpp: the table, its JSON codec and file, validation, the text printer), the
# progress bar and the parallel prediction evaluation. No GL, no ImGui, so the app tests link it alone.
add_library(riftlab_app_config STATIC config_table.cpp config_validate.cpp config_codec.cpp config_printer.cpp
            progress.cpp parallel_eval.cpp)
target_include_directories(riftlab_app_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_config PUBLIC riftlab_app_io riftlab_tracker riftlab_render_math nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE riftlab_warnings)
# SHA-256 for the provenance of evaluation results (issue 29).
target_sources(riftlab_app_config PRIVATE sha256.cpp)

add_library(riftlab_app_lib STATIC
    cli.cpp cmd_demo.cpp cmd_render.cpp cmd_record.cpp cmd_sim.cpp cmd_info.cpp cmd_calibrate.cpp
    cmd_eval_orientation.cpp cmd_eval_prediction.cpp cmd_eval_position.cpp cmd_eval_stability.cpp
    cmd_recover.cpp
)
target_include_directories(riftlab_app_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_lib PUBLIC riftlab_tracker riftlab_log riftlab_app_io CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE riftlab_warnings)

# CLI11 and nlohmann/json are header-only and slow to parse: parse them once.
target_precompile_headers(riftlab_app_lib PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)

target_sources(riftlab_app_lib PRIVATE demo_output.cpp)  # the demo's output folder (issue 19)
# The eval commands' bodies (issue 21 item 6; their logs read one way, app/eval/read_logs.hpp), calibrate's, record's
# and sim's.
target_sources(riftlab_app_lib PRIVATE eval/eval_orientation.cpp eval/eval_position.cpp eval/eval_prediction.cpp
    eval/eval_stability.cpp run_calibrate.cpp run_record.cpp run_sim.cpp)
target_sources(riftlab_app_lib PRIVATE eval/provenance.cpp)  # the eval commands' provenance (issue 29)
# The demo loop (issue 21): DemoSession, its display (headless, one window, HMD + desktop window), frames.csv.
target_sources(riftlab_app_lib PRIVATE demo/demo_session.cpp demo/demo_display.cpp demo/frame_log.cpp demo/replay_setup.cpp
    demo/render_view.cpp)

add_executable(riftlab main.cpp)
target_link_libraries(riftlab PRIVATE riftlab_app_lib riftlab_warnings)

# The tuning UI (app/ui: riftlab_ui) and the --source factory.
add_subdirectory(ui)
target_sources(riftlab_app_lib PRIVATE sources/source_factory.cpp interrupt.cpp)
target_sources(riftlab_app_lib PRIVATE sources/replay_source.cpp)  # SampleSource over a log (issue 2)
target_link_libraries(riftlab_app_lib PUBLIC riftlab_ui)

# GL contexts (OSMesa headless, GLFW window) and the ImGui renderer backend on the glad loader (app/platform).
add_subdirectory(platform)
target_link_libraries(riftlab_app_lib PUBLIC riftlab_platform)

# Evaluation plots (app/plot: riftlab_plot) and the simulated-head source (issue 3).
add_subdirectory(plot)
target_sources(riftlab_app_lib PRIVATE sources/sim_source.cpp)
target_link_libraries(riftlab_app_lib PUBLIC riftlab_plot)

# The DK1 over hidapi and the DK1 emulator: --source device|emulator|raw:FILE, riftlab info and record (issue 4).
target_sources(riftlab_app_lib PRIVATE sources/device_source.cpp)
# Whether this user can open the DK1 (riftlab info) and the udev help naming the installed rule (issue 28 item 3).
target_sources(riftlab_app_lib PRIVATE dk1_access.cpp)
target_compile_definitions(riftlab_app_lib PRIVATE RIFTLAB_UDEV_RULE="${RIFTLAB_UDEV_RULE}")
target_link_libraries(riftlab_app_lib PUBLIC riftlab_hid_real riftlab_hid_emu)
