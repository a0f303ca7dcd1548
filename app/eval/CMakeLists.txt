# riftlab_app_eval: what the eval commands share: logs read in parallel and in order (read_logs.hpp, the parallel
# runner), the provenance of their results (version, command line, parameters, inputs' SHA-256).
add_library(riftlab_app_eval STATIC parallel_eval.cpp provenance.cpp)
target_include_directories(riftlab_app_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_app_eval PUBLIC riftlab_app_config riftlab_app_sources riftlab_app_common riftlab_log
                      nlohmann_json::nlohmann_json Threads::Threads PRIVATE riftlab_warnings)
