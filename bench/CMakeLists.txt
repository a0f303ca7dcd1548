add_executable(riftlab-bench main.cpp bench_fusion.cpp bench_prediction.cpp bench_device.cpp bench_render.cpp
               bench_soak.cpp bench_io.cpp bench_windows.cpp)
target_include_directories(riftlab-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(riftlab-bench PRIVATE RIFTLAB_BROAD_DIR="${RIFTLAB_BROAD_DIR}")
target_link_libraries(riftlab-bench PRIVATE riftlab_app_cli riftlab_warnings)
