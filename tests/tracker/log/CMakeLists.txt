riftlab_add_tests(riftlab_log_tests LABELS "unit" SOURCES test_imu_log.cpp LIBS riftlab_log ZLIB::ZLIB)
# The reader before the block reader, kept only to compare the reader with (tests/tracker/log/reference_imu_log.cpp).
add_library(riftlab_log_reference STATIC reference_imu_log.cpp)
target_include_directories(riftlab_log_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_log_reference PUBLIC riftlab_log PRIVATE ZLIB::ZLIB riftlab_warnings)
riftlab_add_tests(riftlab_log_reference_tests LABELS "unit" SOURCES test_imu_log_reference.cpp
    LIBS riftlab_log riftlab_log_reference ZLIB::ZLIB)
if(RIFTLAB_HAVE_BROAD)
    riftlab_add_tests(riftlab_log_broad_tests LABELS "broad" SOURCES test_imu_log_broad.cpp
        LIBS riftlab_log riftlab_log_reference)
else()
    message(STATUS "riftlab: BROAD data not found at ${RIFTLAB_BROAD_DIR}; log BROAD tests not registered")
endif()
