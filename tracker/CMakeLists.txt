# riftlab_tracker: the pure, deterministic core. Eigen only: no hidapi, GL, threads, clocks, file IO or logging.
# Each area adds its sources from its own folder (target_sources), so areas can grow independently.
add_library(riftlab_tracker STATIC)
target_include_directories(riftlab_tracker PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(riftlab_tracker PUBLIC cxx_std_20)
target_link_libraries(riftlab_tracker PUBLIC riftlab_base Eigen3::Eigen PRIVATE riftlab_warnings)

foreach(area fusion calibration eval predict body sim dk1 emulator)
    add_subdirectory(${area})
endforeach()

# Edges: logs on disk (zlib) and the DK1 over hidapi (threads). Separate targets so the core stays pure.
add_subdirectory(log)
add_subdirectory(hid)
