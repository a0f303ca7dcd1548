# App tests. unit: config file (round trip, every validation error), progress bar, plot series, calibration wizard,
# --source parsing. gl: `riftlab demo` headless (frames, CSV), the tuning UI golden image, and under Xvfb a real
# window whose screenshot (imagemagick `import -window root`) must show the stereo scene and the panels.
riftlab_add_tests(riftlab_app_tests LABELS "unit"
    SOURCES test_config.cpp test_progress.cpp test_ui_model.cpp test_source.cpp test_parallel_eval.cpp
        test_toasts.cpp test_live_comparison.cpp test_replay_transport.cpp test_hud.cpp
    LIBS riftlab_app_lib)
# Every field of the params structs in AppConfig has a row in the config table or a listed exclusion (issue 21).
riftlab_add_tests(riftlab_config_fields_tests LABELS "unit" SOURCES test_config_fields.cpp LIBS riftlab_app_config)
# Installed layout (issue 19): the data-dir lookup and the demo's output folder (unit); `riftlab --version` and the
# error naming the folder tried when RIFTLAB_DATA_DIR points nowhere (gl: the error comes after the OSMesa context).
riftlab_add_tests(riftlab_install_tests LABELS "unit" SOURCES test_install_layout.cpp LIBS riftlab_app_lib)
# The Rift's monitor from the monitor list and --hmd-monitor (issue 21; pure, no display).
riftlab_add_tests(riftlab_hmd_monitor_tests LABELS "unit" SOURCES test_hmd_monitor.cpp LIBS riftlab_app_lib)
add_test(NAME riftlab_version_names_revision_and_data_dir
    COMMAND sh -c [=[out="$("$0" --version)" && printf '%s\n' "$out" &&
        printf '%s\n' "$out" | grep -Eq '^riftlab [0-9]+[.][0-9]+[.][0-9]+ [(]git [0-9a-z.-]+[)]$' &&
        printf '%s\n' "$out" | grep -q '^data: .*/share/riftlab (next to the executable)$']=] $<TARGET_FILE:riftlab>)
add_test(NAME riftlab_missing_data_dir_is_a_clear_error
    COMMAND sh -c [=[err="$(RIFTLAB_DATA_DIR=/nonexistent/riftlab-data "$0" render --headless --out "$1/x.png" 2>&1)";
        rc=$?; printf '%s\n' "$err"; test $rc = 1 && test ! -e "$1/x.png" &&
        printf '%s\n' "$err" | grep -q 'tried RIFTLAB_DATA_DIR=/nonexistent/riftlab-data (no such folder)']=]
        $<TARGET_FILE:riftlab> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(riftlab_version_names_revision_and_data_dir PROPERTIES LABELS "unit" TIMEOUT 60)
# Issue 17: `riftlab eval stability` over simulated heads facing away from north (and a magnet pass): JSON with
# the documented keys and no 100 ms window over the bound; a bad input is an error.
add_test(NAME riftlab_eval_stability_sim_within_bound
    COMMAND sh -c [=[out="$("$0" eval stability sim:look_around:2 sim:magnet_pass:3 sim:rest:1 --seconds 20 --json)" &&
        printf '%s\n' "$out" && for k in max_correction_deg_s p99_correction_deg_s windows_over_bound max_correction_at_s;
        do printf '%s\n' "$out" | grep -q "\"$k\"" || exit 1; done &&
        test "$(printf '%s\n' "$out" | grep -c '"windows_over_bound": 0')" = 4 &&
        ! "$0" eval stability sim:moonwalk 2>/dev/null]=] $<TARGET_FILE:riftlab>)
set_tests_properties(riftlab_eval_stability_sim_within_bound PROPERTIES LABELS "unit" TIMEOUT 120)
if(RIFTLAB_HAVE_BROAD)
    file(GLOB riftlab_broad_logs ${RIFTLAB_BROAD_DIR}/*.csv.gz)
    add_test(NAME riftlab_eval_stability_broad_within_bound
        COMMAND sh -c [=[out="$("$@" --json)" && printf '%s\n' "$out" &&
            test "$(printf '%s\n' "$out" | grep -c '"windows_over_bound": 0')" = 15]=] sh
            $<TARGET_FILE:riftlab> eval stability ${riftlab_broad_logs})
    set_tests_properties(riftlab_eval_stability_broad_within_bound PROPERTIES LABELS "broad" TIMEOUT 300)
endif()

set_tests_properties(riftlab_missing_data_dir_is_a_clear_error PROPERTIES LABELS "gl" TIMEOUT 60)

if(NOT RIFTLAB_GL_TESTS)
    message(STATUS "riftlab: RIFTLAB_GL_TESTS is OFF: the demo and UI screenshot tests are left out")
    return()
endif()
find_program(RIFTLAB_XVFB_RUN xvfb-run)
find_program(RIFTLAB_IMPORT import)
set(app_gl_sources test_demo_headless.cpp test_ui_golden.cpp test_hud_golden.cpp screenshot_checks.cpp
    ../render_gl/image_compare.cpp)
if(RIFTLAB_XVFB_RUN AND RIFTLAB_IMPORT)
    list(APPEND app_gl_sources test_demo_window.cpp)
else()
    message(STATUS "riftlab: xvfb-run or import (imagemagick) missing: the windowed demo test is left out "
                   "(scripts/setup.sh installs both)")
endif()
# x_server: the tests that start an X server (xvfb-run here, scripts/x-two-monitors.sh below) take turns.
riftlab_add_tests(riftlab_app_gl_tests LABELS "gl" RESOURCE_LOCK x_server
    SOURCES ${app_gl_sources}
    LIBS riftlab_app_lib)
add_dependencies(riftlab_app_gl_tests riftlab)
target_compile_definitions(riftlab_app_gl_tests PRIVATE
    RIFTLAB_BIN="$<TARGET_FILE:riftlab>"
    RIFTLAB_XVFB_RUN="${RIFTLAB_XVFB_RUN}"
    RIFTLAB_IMPORT="${RIFTLAB_IMPORT}"
    RIFTLAB_APP_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    RIFTLAB_APP_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")

# The desktop window's drawing thread on two OSMesa contexts (no display needed); small, so that the TSan stage
# (scripts/ci/tsan.sh) builds it alone.
riftlab_add_tests(riftlab_desktop_thread_tests LABELS "gl" SOURCES test_desktop_thread.cpp LIBS riftlab_platform)

# Two monitors (issue 21): scripts/x-two-monitors.sh starts Xorg with the dummy driver (which needs root here) and
# stops it after; xdotool taps keys through it. The HMD and desktop windows' screenshots, and key taps that all act.
find_program(RIFTLAB_XORG Xorg)
find_program(RIFTLAB_XDOTOOL xdotool)
execute_process(COMMAND id -u OUTPUT_VARIABLE riftlab_uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if(RIFTLAB_XORG AND RIFTLAB_XDOTOOL AND riftlab_uid STREQUAL "0")
    riftlab_add_tests(riftlab_app_two_windows_tests LABELS "gl" RESOURCE_LOCK x_server
        SOURCES test_demo_two_windows.cpp screenshot_checks.cpp LIBS riftlab_app_lib)
    add_dependencies(riftlab_app_two_windows_tests riftlab)
    target_compile_definitions(riftlab_app_two_windows_tests PRIVATE
        RIFTLAB_BIN="$<TARGET_FILE:riftlab>"
        RIFTLAB_X_TWO_MONITORS="${PROJECT_SOURCE_DIR}/scripts/x-two-monitors.sh"
        RIFTLAB_XDOTOOL="${RIFTLAB_XDOTOOL}"
        RIFTLAB_APP_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")
else()
    message(STATUS "riftlab: Xorg, xdotool or root missing: the two-monitor demo tests are left out")
endif()
