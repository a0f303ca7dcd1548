riftlab_add_tests(riftlab_log_tests LABELS "unit"
    SOURCES test_imu_log.cpp test_replay_source.cpp ${PROJECT_SOURCE_DIR}/app/sources/replay_source.cpp
    LIBS riftlab_log ZLIB::ZLIB)
if(RIFTLAB_HAVE_BROAD)
    riftlab_add_tests(riftlab_log_broad_tests LABELS "broad" SOURCES test_imu_log_broad.cpp LIBS riftlab_log)
else()
    message(STATUS "riftlab: BROAD data not found at ${RIFTLAB_BROAD_DIR}; log BROAD tests not registered")
endif()
