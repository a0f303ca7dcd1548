# DK1 protocol, emulator and device tests. The device tests link riftlab_hid_emu, never the real libhidapi.
riftlab_add_tests(riftlab_device_tests LABELS "unit"
    SOURCES test_dk1_protocol.cpp test_dk1_stream.cpp test_clock_filter.cpp test_firmware.cpp test_device_e2e.cpp
    LIBS riftlab_hid_emu)
