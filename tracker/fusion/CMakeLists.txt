# The orientation filter (secs. 3-6) and the display orientation that shows it without jumps.
add_library(riftlab_tracker_fusion STATIC fusion.cpp display_orientation.cpp)
riftlab_tracker_defaults(riftlab_tracker_fusion)
target_link_libraries(riftlab_tracker_fusion PUBLIC riftlab_tracker_calibration)
