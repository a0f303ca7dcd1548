# riftlab_app_demo: the demo loop (DemoSession), its display (headless, one window, HMD + desktop window),
# its output folder and frames.csv, and replay mode's set-up.
add_library(riftlab_app_demo STATIC demo_session.cpp demo_display.cpp frame_log.cpp replay_setup.cpp demo_output.cpp)
target_include_directories(riftlab_app_demo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_demo PUBLIC riftlab_app_ui riftlab_app_platform riftlab_app_plot riftlab_app_sources
                      riftlab_app_config riftlab_app_common PRIVATE riftlab_warnings)
