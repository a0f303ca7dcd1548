# DK1 protocol (pure): report encode/decode, timestamp unwrapping, lost-sample accounting, device-to-host clock filter.
target_sources(riftlab_tracker PRIVATE dk1_protocol.cpp dk1_stream.cpp clock_filter.cpp)
