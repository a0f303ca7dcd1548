# riftlab_ui: the ImGui tuning panels, live plots and replay mode. Knows nothing of windows or GL: it builds ImGui
# draw lists that the platform's renderer backend (app/platform) draws.
pkg_check_modules(RIFTLAB_IMGUI REQUIRED IMPORTED_TARGET imgui)
add_library(riftlab_ui STATIC)
target_include_directories(riftlab_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_ui PUBLIC riftlab_app_config riftlab_tracker riftlab_log PkgConfig::RIFTLAB_IMGUI
                      PRIVATE riftlab_warnings)
target_sources(riftlab_ui PRIVATE plot_series.cpp mag_wizard.cpp tuning_ui.cpp replay_panel.cpp toasts.cpp
                                  plot_widget.cpp live_comparison.cpp hud.cpp)
