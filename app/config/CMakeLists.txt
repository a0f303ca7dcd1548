# riftlab_app_config: the config (config.hpp: the table, its JSON codec and file, validation, the text printer). No
# GL, no ImGui, so the app tests and the config fuzz target link it alone.
add_library(riftlab_app_config STATIC config_table.cpp config_validate.cpp config_codec.cpp config_printer.cpp)
target_include_directories(riftlab_app_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_config PUBLIC riftlab_app_common riftlab_tracker riftlab_render_math
                      nlohmann_json::nlohmann_json PRIVATE riftlab_warnings)
