# riftlab_app_sources: where samples come from (--source): the DK1 over hidapi and the DK1 emulator
# (device|emulator|raw:FILE), the simulated head, a log (replay:FILE); and whether this user can open the DK1, with
# the udev help naming the installed rule.
add_library(riftlab_app_sources STATIC source_factory.cpp device_source.cpp replay_source.cpp sim_source.cpp
            dk1_access.cpp)
target_include_directories(riftlab_app_sources PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(riftlab_app_sources PRIVATE RIFTLAB_UDEV_RULE="${RIFTLAB_UDEV_RULE}")
target_link_libraries(riftlab_app_sources PUBLIC riftlab_app_common riftlab_tracker riftlab_log riftlab_render_math
                      riftlab_hid_real riftlab_hid_emu PRIVATE riftlab_warnings)
