# riftlab_hid: the only code that touches hidapi and threads (reader thread, queue, keep-alive). It calls hidapi only
# through a HidApi table (hid_api.hpp), so it does not link a hidapi library itself:
#   riftlab_hid_real  binds the table to the system libhidapi-hidraw (the app's --source device);
#   riftlab_hid_emu   binds it to an emulated bus with the DK1 firmware emulator (tests, --source emulator, bench).
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)

add_library(riftlab_hid STATIC dk1_device.cpp raw_log.cpp)
target_include_directories(riftlab_hid PUBLIC ${PROJECT_SOURCE_DIR} ${HIDAPI_INCLUDE_DIRS})
target_link_libraries(riftlab_hid PUBLIC riftlab_tracker Threads::Threads PRIVATE riftlab_warnings)

add_library(riftlab_hid_real STATIC hid_api_real.cpp)
target_link_libraries(riftlab_hid_real PUBLIC riftlab_hid PkgConfig::HIDAPI PRIVATE riftlab_warnings)

add_library(riftlab_hid_emu STATIC emulated_hid.cpp)
target_link_libraries(riftlab_hid_emu PUBLIC riftlab_hid PRIVATE riftlab_warnings)
