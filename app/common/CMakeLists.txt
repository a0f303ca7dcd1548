# riftlab_app_common: what every part of the app shares: the one rule for output and input files (atomic_file.hpp),
# Ctrl-C, the progress bar, SHA-256, the version, the key table, the Eigen-to-GLM pose conversion.
add_library(riftlab_app_common STATIC atomic_file.cpp interrupt.cpp progress.cpp sha256.cpp)
target_include_directories(riftlab_app_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_common PUBLIC riftlab_tracker riftlab_render_math PRIVATE riftlab_warnings)
