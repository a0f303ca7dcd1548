# riftlab_log: IMU logs on disk (riftlab CSV, BROAD .csv.gz). IO lives here, at the edge, not in riftlab_tracker.
add_library(riftlab_log STATIC imu_log.cpp log_parser.cpp log_reader.cpp log_writer.cpp log_cut.cpp)
target_include_directories(riftlab_log PUBLIC ${PROJECT_SOURCE_DIR})
# libdeflate (Debian's libdeflate-dev, scripts/setup.sh) inflates whole gzip members; zlib reads what it refuses.
find_library(RIFTLAB_LIBDEFLATE deflate)
find_path(RIFTLAB_LIBDEFLATE_INCLUDE libdeflate.h)
if(NOT RIFTLAB_LIBDEFLATE OR NOT RIFTLAB_LIBDEFLATE_INCLUDE)
    message(FATAL_ERROR "riftlab: libdeflate not found (install libdeflate-dev: scripts/setup.sh)")
endif()
target_include_directories(riftlab_log PRIVATE ${RIFTLAB_LIBDEFLATE_INCLUDE})
target_link_libraries(riftlab_log PUBLIC riftlab_tracker PRIVATE ZLIB::ZLIB ${RIFTLAB_LIBDEFLATE} riftlab_warnings)
