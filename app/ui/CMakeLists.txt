# riftlab_app_ui: the ImGui tuning panels, live plots and replay mode. Knows nothing of windows or GL: it builds
# ImGui draw lists that the platform's renderer backend (app/platform) draws.
add_library(riftlab_app_ui STATIC plot_series.cpp mag_wizard.cpp tuning_ui.cpp replay_panel.cpp toasts.cpp
            plot_widget.cpp live_comparison.cpp hud.cpp)
target_include_directories(riftlab_app_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_ui PUBLIC riftlab_app_eval riftlab_app_config riftlab_app_sources riftlab_app_common
                      riftlab_tracker riftlab_log PkgConfig::RIFTLAB_IMGUI PRIVATE riftlab_warnings)
