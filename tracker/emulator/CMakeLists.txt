# DK1 firmware emulator (pure): samples in, report bytes out, feature reports answered; time passed in as ticks.
add_library(riftlab_tracker_emulator STATIC dk1_firmware.cpp)
riftlab_tracker_defaults(riftlab_tracker_emulator)
target_link_libraries(riftlab_tracker_emulator PUBLIC riftlab_tracker_dk1)
