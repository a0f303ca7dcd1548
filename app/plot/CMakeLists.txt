# riftlab_app_plot: PNG line plots for the evaluation figures (stb_image_write + stb_easy_font from libstb-dev).
add_library(riftlab_app_plot STATIC png_plot.cpp)
target_include_directories(riftlab_app_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_plot PUBLIC riftlab_app_common riftlab_tracker PRIVATE riftlab_warnings)
