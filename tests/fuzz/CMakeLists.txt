# libFuzzer targets (clang, -DRIFTLAB_FUZZ=ON; see scripts/ci/fuzz.sh and docs/reliability.md). Each target is
# fuzz_<name>: its harness (fuzz_<name>.cpp, a function of fuzz_targets.hpp) plus the shared entry point. The
# libraries under test are built with coverage (fuzzer-no-link) and ASan+UBSan by cmake/riftlab_options.cmake.
# The list of built targets goes to fuzz_targets.txt.

set(RIFTLAB_FUZZ_TARGETS "")

# riftlab_add_fuzzer(NAME ENTRY function SOURCES ... LIBS ...)
function(riftlab_add_fuzzer name)
    cmake_parse_arguments(F "" "ENTRY" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} fuzz_main.cpp fuzz_check.cpp ${F_SOURCES})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE RIFTLAB_FUZZ_ENTRY=${F_ENTRY})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE riftlab_warnings ${F_LIBS})
    set(RIFTLAB_FUZZ_TARGETS ${RIFTLAB_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

riftlab_add_fuzzer(fuzz_dk1_input_report ENTRY fuzzDk1InputReport
                   SOURCES fuzz_dk1_input_report.cpp LIBS riftlab_tracker)
riftlab_add_fuzzer(fuzz_dk1_feature_reports ENTRY fuzzDk1FeatureReports
                   SOURCES fuzz_dk1_feature_reports.cpp LIBS riftlab_tracker)
riftlab_add_fuzzer(fuzz_raw_reports ENTRY fuzzRawReports SOURCES fuzz_raw_reports.cpp LIBS riftlab_hid)

riftlab_add_fuzzer(fuzz_imu_log ENTRY fuzzImuLog SOURCES fuzz_imu_log.cpp LIBS riftlab_log ZLIB::ZLIB)

# The config reader: its own small library (app/config/CMakeLists.txt), so the fuzz build does not compile the whole
# application for it.
riftlab_add_fuzzer(fuzz_config ENTRY fuzzConfig SOURCES fuzz_config.cpp LIBS riftlab_app_config)

# The targets above instrument only the parsers' libraries; riftlab_fuzz_light builds them (the short CI stage).
set(RIFTLAB_FUZZ_LIGHT_TARGETS ${RIFTLAB_FUZZ_TARGETS})

# The option parser: the whole application's command definitions (app/cli/: cli.cpp and every cmd_*.cpp), commands not
# run. It instruments the whole application (about three times the CPU of the other targets' build), so the short
# CI stage leaves it out; its corpus is replayed by the unit suite (also under ASan), the long run fuzzes it.
riftlab_add_fuzzer(fuzz_cli ENTRY fuzzCli SOURCES fuzz_cli.cpp LIBS riftlab_app_cli)

add_custom_target(riftlab_fuzz_all DEPENDS ${RIFTLAB_FUZZ_TARGETS})
add_custom_target(riftlab_fuzz_light DEPENDS ${RIFTLAB_FUZZ_LIGHT_TARGETS})
list(JOIN RIFTLAB_FUZZ_TARGETS "\n" _fuzz_list)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_targets.txt "${_fuzz_list}\n")
list(JOIN RIFTLAB_FUZZ_LIGHT_TARGETS "\n" _fuzz_light_list)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_targets_light.txt "${_fuzz_light_list}\n")
message(STATUS "riftlab fuzz targets: ${RIFTLAB_FUZZ_TARGETS}")
