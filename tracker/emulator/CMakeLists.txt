# DK1 firmware emulator (pure): samples in, report bytes out, feature reports answered; time passed in as ticks.
target_sources(riftlab_tracker PRIVATE dk1_firmware.cpp)
