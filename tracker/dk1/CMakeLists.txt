# DK1 protocol (pure): report encode/decode, timestamp unwrapping, lost-sample accounting, device-to-host clock filter.
add_library(riftlab_tracker_dk1 STATIC dk1_protocol.cpp dk1_stream.cpp clock_filter.cpp)
riftlab_tracker_defaults(riftlab_tracker_dk1)
