# Reliability tests (docs/reliability.md): fault injection through damaged files, the filter's input, the config
# reader and the emulated device; the fuzz corpus replayed through the fuzz harnesses (regression tests of every
# crash found); a recorder killed with SIGKILL.
set(_fuzz ${PROJECT_SOURCE_DIR}/tests/fuzz)
riftlab_add_tests(riftlab_reliability_tests LABELS "unit"
    SOURCES test_log_faults.cpp test_fusion_faults.cpp test_config_faults.cpp test_fuzz_corpus.cpp
        test_stream_faults.cpp ${_fuzz}/fuzz_check.cpp ${_fuzz}/fuzz_imu_log.cpp ${_fuzz}/fuzz_config.cpp
        ${_fuzz}/fuzz_dk1_input_report.cpp ${_fuzz}/fuzz_dk1_feature_reports.cpp ${_fuzz}/fuzz_raw_reports.cpp
        ${_fuzz}/fuzz_cli.cpp
    LIBS riftlab_log riftlab_app_config riftlab_hid riftlab_app_cli ZLIB::ZLIB)
target_compile_definitions(riftlab_reliability_tests PRIVATE RIFTLAB_FUZZ_CORPUS_DIR="${_fuzz}/corpus")

# The recorder killed with SIGKILL (runs build/bin/riftlab).
riftlab_add_tests(riftlab_reliability_record_tests LABELS "unit" SOURCES test_record_kill.cpp LIBS riftlab_log)
target_compile_definitions(riftlab_reliability_record_tests PRIVATE RIFTLAB_APP_EXE="$<TARGET_FILE:riftlab>")
add_dependencies(riftlab_reliability_record_tests riftlab)
# The bad-input suite: the real binary over generated bad inputs, full disks and signals.
riftlab_add_tests(riftlab_bad_input_tests LABELS "unit" SOURCES test_bad_inputs.cpp LIBS riftlab_log)
target_compile_definitions(riftlab_bad_input_tests PRIVATE RIFTLAB_APP_EXE="$<TARGET_FILE:riftlab>")
add_dependencies(riftlab_bad_input_tests riftlab)
# Outputs no one can hijack, tear or lose: the output primitive over generated paths, then the binary.
riftlab_add_tests(riftlab_output_tests LABELS "unit" SOURCES test_outputs.cpp
                  LIBS riftlab_app_common riftlab_log ZLIB::ZLIB)
target_compile_definitions(riftlab_output_tests PRIVATE RIFTLAB_APP_EXE="$<TARGET_FILE:riftlab>"
                           RIFTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(riftlab_output_tests riftlab)
if(TARGET riftlab-bench)  # riftlab-bench io's temporary folder (item 11)
    target_compile_definitions(riftlab_output_tests PRIVATE RIFTLAB_BENCH_EXE="$<TARGET_FILE:riftlab-bench>")
    add_dependencies(riftlab_output_tests riftlab-bench)
endif()
# `sim --trajectory` through the binary.
riftlab_add_tests(riftlab_sim_trajectory_tests LABELS "unit" SOURCES test_sim_trajectory.cpp LIBS riftlab_log)
target_compile_definitions(riftlab_sim_trajectory_tests PRIVATE RIFTLAB_APP_EXE="$<TARGET_FILE:riftlab>")
add_dependencies(riftlab_sim_trajectory_tests riftlab)
# Points 3-4: evaluations one can repeat, no silent clamps.
find_package(nlohmann_json 3 REQUIRED)
# (stb_image decodes eval orientation's PNGs; its implementation compiled in the test itself.)
pkg_check_modules(RIFTLAB_TEST_STB REQUIRED IMPORTED_TARGET stb)
riftlab_add_tests(riftlab_eval_repeatable_tests LABELS "unit" SOURCES test_eval_repeatable.cpp
                  LIBS nlohmann_json::nlohmann_json PkgConfig::RIFTLAB_TEST_STB)
target_compile_definitions(riftlab_eval_repeatable_tests PRIVATE RIFTLAB_APP_EXE="$<TARGET_FILE:riftlab>"
                           STB_IMAGE_IMPLEMENTATION STBI_ONLY_PNG)
add_dependencies(riftlab_eval_repeatable_tests riftlab)
# Point 2: the predictors on the 10 shared head-motion traces through `sim --trajectory` (only with the data).
if(RIFTLAB_HAVE_HEADMOTION)
    riftlab_add_tests(riftlab_headmotion_prediction_tests LABELS "headmotion"
                      SOURCES test_headmotion_prediction.cpp LIBS nlohmann_json::nlohmann_json)
    target_compile_definitions(riftlab_headmotion_prediction_tests PRIVATE
        RIFTLAB_APP_EXE="$<TARGET_FILE:riftlab>" RIFTLAB_HEADMOTION_DIR="${RIFTLAB_HEADMOTION_DIR}")
    add_dependencies(riftlab_headmotion_prediction_tests riftlab)
else()
    message(STATUS "riftlab: riftlab_headmotion_prediction_tests left out (no traces at ${RIFTLAB_HEADMOTION_DIR})")
endif()

# Through the whole device path (reader thread on the emulated bus): also run by the TSan stage.
riftlab_add_tests(riftlab_reliability_device_tests LABELS "unit" SOURCES test_device_faults.cpp LIBS riftlab_hid_emu)
