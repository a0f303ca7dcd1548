# App tests. unit: config file (round trip, every validation error), progress bar, plot series, calibration wizard,
# --source parsing. gl: `riftlab demo` headless (frames, CSV), the tuning UI golden image, and under Xvfb a real
# window whose screenshot (imagemagick `import -window root`) must show the stereo scene and the panels.
riftlab_add_tests(riftlab_app_tests LABELS "unit"
    SOURCES config/test_config.cpp common/test_progress.cpp common/test_keys.cpp sources/test_source.cpp
        sources/test_replay_source.cpp sources/test_replay_transport.cpp sources/test_dk1_access.cpp
        eval/test_parallel_eval.cpp ui/test_ui_model.cpp ui/test_toasts.cpp ui/test_live_comparison.cpp ui/test_hud.cpp
        ui/test_plot_axes.cpp
    LIBS riftlab_app_cli)
riftlab_add_tests(riftlab_sha256_tests LABELS "unit" SOURCES common/test_sha256.cpp LIBS riftlab_app_common)
# Every field of the params structs in AppConfig has a row in the config table or a listed exclusion.
# every row a config key, a docs/app.md row and a UI panel.
riftlab_add_tests(riftlab_config_fields_tests LABELS "unit" SOURCES config/test_config_fields.cpp
    LIBS riftlab_app_config riftlab_app_ui)
# Installed layout: the data-dir lookup and the demo's output folder (unit); `riftlab --version` and the
# error naming the folder tried when RIFTLAB_DATA_DIR points nowhere (gl: the error comes after the OSMesa context).
riftlab_add_tests(riftlab_install_tests LABELS "unit" SOURCES demo/test_install_layout.cpp LIBS riftlab_app_cli)
# The Rift's monitor from the monitor list and --hmd-monitor (pure, no display).
riftlab_add_tests(riftlab_hmd_monitor_tests LABELS "unit" SOURCES platform/test_hmd_monitor.cpp LIBS riftlab_app_cli)
riftlab_add_tests(riftlab_demo_script_tests LABELS "unit" SOURCES demo/test_demo_script.cpp LIBS riftlab_app_cli)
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
# `cmake --install` puts the udev rule under a name that sorts before systemd's 73-seat-late.rules
# (where TAG+="uaccess" is applied), and only that one.
add_test(NAME riftlab_install_udev_rule_before_73
    COMMAND sh -c [=[p="$1/udev-install" && rm -rf "$p" && "$0" --install "$2" --prefix "$p" >/dev/null &&
        cd "$p/lib/udev/rules.d" && ls && test "$(ls | wc -l)" = 1 && n="$(ls)" &&
        test "$(printf '%s\n' "$n" 73-seat-late.rules | LC_ALL=C sort | head -n 1)" = "$n" &&
        test "$n" != 73-seat-late.rules && grep -q 'TAG+="uaccess"' "$n" && grep -q 'GROUP="plugdev"' "$n"]=]
        ${CMAKE_COMMAND} ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(riftlab_install_udev_rule_before_73 PROPERTIES LABELS "unit" TIMEOUT 120)
# `riftlab info` names the DK1's hidraw node(s) and whether they open; with no DK1 it says so.
add_test(NAME riftlab_info_names_the_hidraw_node
    COMMAND sh -c [=[out="$(env -u DISPLAY -u WAYLAND_DISPLAY "$0" info 2>&1)"; rc=$?; printf '%s\n' "$out" &&
        printf '%s\n' "$out" | grep -q '^hidraw node: ' &&
        if printf '%s\n' "$out" | grep -q '^hidraw node: *none: no DK1 on the USB bus'; then test $rc = 1; fi]=]
        $<TARGET_FILE:riftlab>)
set_tests_properties(riftlab_info_names_the_hidraw_node PROPERTIES LABELS "unit" TIMEOUT 60)
# `riftlab record` with stderr not a terminal writes a plain progress line every 10 s of recording
# (elapsed, samples/s, samples, lost, size) and no carriage return; the first line says Ctrl-C keeps the data.
add_test(NAME riftlab_record_progress_lines_when_not_a_terminal
    COMMAND sh -c [=[d="$1/record_progress" && rm -rf "$d" && mkdir -p "$d" &&
        "$0" record --source emulator --seconds 25 --out "$d/take.csv" 2>"$d/err" >"$d/out" &&
        cat "$d/err" "$d/out" && grep -q 'Ctrl-C stops and keeps the data' "$d/err" &&
        test "$(grep -c '^record  ' "$d/err")" = 2 &&
        grep -Eq '^record  10[.]0 s / 25 s  [0-9]+ samples/s  [0-9]+ samples  lost [0-9]+  [0-9.]+ [KM]iB$' "$d/err" &&
        grep -q '^record  20[.]0 s / 25 s' "$d/err" && test "$(tr -cd '\r' <"$d/err" | wc -c)" = 0 &&
        grep -q '^recorded ' "$d/out" && test -s "$d/take.csv"]=] $<TARGET_FILE:riftlab> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(riftlab_record_progress_lines_when_not_a_terminal PROPERTIES LABELS "unit" TIMEOUT 120)
# every generated man page has FILES, ENVIRONMENT (RIFTLAB_DATA_DIR), EXAMPLES, SEE ALSO and the
# udev step; riftlab-demo's lists the keys (from `demo --help`, i.e. app/common/keys.hpp's table).
if(TARGET riftlab_man)
    add_test(NAME riftlab_man_pages_have_the_sections
        COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_man_pages.sh ${RIFTLAB_MAN_DIR} ${RIFTLAB_UDEV_RULE})
    set_tests_properties(riftlab_man_pages_have_the_sections PROPERTIES LABELS "unit" TIMEOUT 60)
endif()
# `riftlab eval stability` judges the displayed orientation against the truth; the tests assert
# properties, not the filter's accuracy. Each script runs under sh -c with vals KEY defined: the KEY's values in the
# JSON in $out, one a line (the files' in order, then the pooled one).
function(riftlab_add_stability_test name labels timeout script)
    set(vals [=[vals() { printf '%s\n' "$out" | sed -n "s/^ *\"$1\": \([-0-9.e+]*\|null\),\{0,1\}$/\1/p"; }]=])
    add_test(NAME ${name} COMMAND sh -c "${vals}\n${script}" ${ARGN})
    set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
endfunction()
# Every key per input and pooled (the limiter's under limiter_, and the limiter holds its own bound); --out writes
# one PNG per input; a bad input is an error.
riftlab_add_stability_test(riftlab_eval_stability_sim_keys unit 120
    [=[out="$("$0" eval stability sim:look_around:2 sim:magnet_pass:3 sim:rest:1 --seconds 20 --json --out "$1/stab" --force)" &&
        printf '%s\n' "$out" &&
        for k in samples truth_samples display_mean_err_deg display_p99_err_deg display_max_err_deg \
            display_mean_err_after_30s_deg time_to_within_1deg_s world_window_ms world_motion_max_deg_s \
            world_motion_max_at_s world_motion_bound_at_max_deg_s world_motion_p99_deg_s world_motion_windows \
            world_motion_windows_over_bound world_motion_windows_over_bound_margin world_motion_windows_skipped \
            limiter_max_correction_deg_s limiter_p99_correction_deg_s limiter_windows_over_bound \
            limiter_max_correction_at_s limiter_windows limiter_total_correction_deg limiter_pending_error_end_deg; do
            test "$(vals $k | wc -l)" = 4 || { echo "key $k: not 4 values"; exit 1; }; done &&
        test "$(vals align_heading_deg | wc -l)" = 3 && test "$(vals align_at_s | wc -l)" = 4 &&
        test "$(vals max_file_mean_err_after_30s_deg | wc -l)" = 1 &&
        vals world_window_ms | awk '$1 != 100 { exit 1 }' &&
        test "$(vals display_mean_err_after_30s_deg | sort -u)" = null &&
        vals truth_samples | awk '$1 < 19000 { exit 1 }' &&
        vals limiter_windows_over_bound | awk '$1 != 0 { exit 1 }' &&
        test "$(od -An -c -N4 "$1/stab/stability_sim_look_around_2.png" | tr -d ' ')" = '211PNG' &&
        test -s "$1/stab/stability_sim_rest_1.png" &&
        ! "$0" eval stability sim:moonwalk 2>/dev/null &&
        ! "$0" eval stability sim:rest --csv 2>/dev/null]=] $<TARGET_FILE:riftlab> ${CMAKE_CURRENT_BINARY_DIR})
# Ideal sensors: the display within tenths of a degree of the truth (a frame mix-up gives tens), from sim: inputs and from a `riftlab sim
# --ideal` log (the log's gt_* columns read as world_from_imu); facing away from north.
riftlab_add_stability_test(riftlab_eval_stability_ideal_sensors_exact unit 120
    [=["$0" sim --scenario look_around --seconds 20 --seed 3 --start-heading-deg 150 --ideal \
            --out "$1/stab_ideal.csv" &&
        out="$("$0" eval stability "$1/stab_ideal.csv" sim:look_around:1 sim:fast_back_and_forth:2 --ideal \
            --seconds 20 --start-heading-deg 120 --json)" && printf '%s\n' "$out" &&
        test "$(vals display_mean_err_deg | wc -l)" = 4 &&
        vals display_mean_err_deg | awk '!($1 < 0.3) { exit 1 }' &&
        vals display_p99_err_deg | awk '!($1 < 1.5) { exit 1 }' &&
        vals world_motion_windows_over_bound_margin | awk '$1 != 0 { exit 1 }']=]
    $<TARGET_FILE:riftlab> ${CMAKE_CURRENT_BINARY_DIR})
# The bound loosened 10-60x (--set display.*): corrections the wearer can see, so apparent world motion over the
# bound of the true speed plus 0.5 deg/s, which the limiter's self-check (its own loosened bound) does not see.
riftlab_add_stability_test(riftlab_eval_stability_detects_loosened_bound unit 120
    [=[out="$("$0" eval stability sim:look_around:1 sim:magnet_pass:3 --seconds 20 --json --set display.correction_max_deg_s=30 \
            --set display.correction_still_deg_s=10 --set display.correction_speed_fraction=0.5)" &&
        printf '%s\n' "$out" &&
        vals world_motion_windows_over_bound_margin | tail -n 1 | awk '!($1 > 0) { exit 1 }' &&
        vals limiter_windows_over_bound | tail -n 1 | awk '$1 != 0 { exit 1 }']=] $<TARGET_FILE:riftlab>)
if(RIFTLAB_HAVE_BROAD)
    # BROAD's optical truth (ENU) in the tracker's world: 1 s world windows chosen for it, every file scored, and
    # errors of degrees, not the tens a frame mix-up gives (a sanity bound, not the filter's accuracy).
    file(GLOB riftlab_broad_logs ${RIFTLAB_BROAD_DIR}/*.csv.gz)
    list(LENGTH riftlab_broad_logs riftlab_broad_count)
    math(EXPR riftlab_broad_values "${riftlab_broad_count} + 1")
    riftlab_add_stability_test(riftlab_eval_stability_broad_truth broad 300
        [=[n="$1"; shift; out="$("$@" --json)" && printf '%s\n' "$out" &&
            test "$(vals world_window_ms | wc -l)" = "$n" && vals world_window_ms | awk '$1 != 1000 { exit 1 }' &&
            vals truth_samples | awk '!($1 > 10000) { exit 1 }' &&
            vals display_mean_err_deg | tail -n 1 | awk '!($1 < 20) { exit 1 }' &&
            vals limiter_windows_over_bound | awk '$1 != 0 { exit 1 }']=] sh ${riftlab_broad_values}
        $<TARGET_FILE:riftlab> eval stability ${riftlab_broad_logs})
endif()

set_tests_properties(riftlab_missing_data_dir_is_a_clear_error PROPERTIES LABELS "gl" TIMEOUT 60)

if(NOT RIFTLAB_GL_TESTS)
    message(STATUS "riftlab: RIFTLAB_GL_TESTS is OFF: the demo and UI screenshot tests are left out")
    return()
endif()
# eval stability measures what the wearer sees: its display orientation per sample (--csv) is the one
# `riftlab demo --headless --replay` writes to frames.csv (pose_t_s, q_w..q_z), at every frame's sample time.
add_test(NAME riftlab_eval_stability_display_is_the_demos
    COMMAND sh -c [=[d="$1/stab_demo" && rm -rf "$d" && mkdir -p "$d/config" &&
        "$0" sim --scenario look_around --seconds 8 --seed 5 --start-heading-deg 120 --out "$d/look.csv" &&
        env -u DISPLAY -u WAYLAND_DISPLAY XDG_CONFIG_HOME="$d/config" "$0" demo --headless --replay "$d/look.csv" \
            --frames 420 --png-every 0 --out "$d/demo" >/dev/null &&
        "$0" eval stability "$d/look.csv" --out "$d/eval" --csv --quiet >/dev/null &&
        awk -F, -v frames=420 -f "$2/scripts/display-vs-demo.awk" \
            "$d/eval/stability_look.csv" "$d/demo/frames.csv"]=]
        $<TARGET_FILE:riftlab> ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(riftlab_eval_stability_display_is_the_demos PROPERTIES LABELS "gl" TIMEOUT 120)
find_program(RIFTLAB_XVFB_RUN xvfb-run)
find_program(RIFTLAB_IMPORT import)
set(app_gl_sources demo/test_demo_headless.cpp ui/test_ui_golden.cpp ui/test_hud_golden.cpp screenshot_checks.cpp
    ../render/gl/image_compare.cpp)
if(RIFTLAB_XVFB_RUN AND RIFTLAB_IMPORT)
    list(APPEND app_gl_sources demo/test_demo_window.cpp)
else()
    message(STATUS "riftlab: xvfb-run or import (imagemagick) missing: the windowed demo test is left out "
                   "(scripts/setup.sh installs both)")
endif()
# x_server: the tests that start an X server (xvfb-run here, scripts/x-two-monitors.sh below) take turns.
riftlab_add_tests(riftlab_app_gl_tests LABELS "gl" RESOURCE_LOCK x_server
    SOURCES ${app_gl_sources}
    LIBS riftlab_app_cli)
add_dependencies(riftlab_app_gl_tests riftlab)
target_compile_definitions(riftlab_app_gl_tests PRIVATE
    RIFTLAB_BIN="$<TARGET_FILE:riftlab>"
    RIFTLAB_XVFB_RUN="${RIFTLAB_XVFB_RUN}"
    RIFTLAB_IMPORT="${RIFTLAB_IMPORT}"
    RIFTLAB_APP_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    RIFTLAB_APP_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")

# The desktop window's drawing thread on two OSMesa contexts (no display needed); small, so that the TSan stage
# (scripts/ci/tsan.sh) builds it alone.
riftlab_add_tests(riftlab_desktop_thread_tests LABELS "gl" SOURCES platform/test_desktop_thread.cpp
    LIBS riftlab_app_platform)

# Two monitors: scripts/x-two-monitors.sh starts Xorg with the dummy driver (which needs root here) and
# stops it after; xdotool taps keys through it. The HMD and desktop windows' screenshots, and key taps that all act.
find_program(RIFTLAB_XORG Xorg)
find_program(RIFTLAB_XDOTOOL xdotool)
execute_process(COMMAND id -u OUTPUT_VARIABLE riftlab_uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if(RIFTLAB_XORG AND RIFTLAB_XDOTOOL AND riftlab_uid STREQUAL "0")
    riftlab_add_tests(riftlab_app_two_windows_tests LABELS "gl" RESOURCE_LOCK x_server
        SOURCES demo/test_demo_two_windows.cpp screenshot_checks.cpp LIBS riftlab_app_cli)
    add_dependencies(riftlab_app_two_windows_tests riftlab)
    target_compile_definitions(riftlab_app_two_windows_tests PRIVATE
        RIFTLAB_BIN="$<TARGET_FILE:riftlab>"
        RIFTLAB_X_TWO_MONITORS="${PROJECT_SOURCE_DIR}/scripts/x-two-monitors.sh"
        RIFTLAB_XDOTOOL="${RIFTLAB_XDOTOOL}"
        RIFTLAB_APP_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")
else()
    message(STATUS "riftlab: Xorg, xdotool or root missing: the two-monitor demo tests are left out")
endif()

# On a desktop: the same two monitors with openbox as window manager. demo: root-window screenshots show the
# stereo view on the Rift's monitor 10 s after start, after the desktop window was activated, after a key press and
# after it was minimised, and after the Rift's monitor was switched off and on; replay: the UI redrawn through pause,
# backward seek, end of log and play from start. Registered always: without Xorg's dummy driver, openbox, xdotool,
# imagemagick or root they print SKIP and why, and ctest counts them as skipped (exit 77).
foreach(mode demo replay)
    add_test(NAME riftlab_hmd_under_wm_${mode}
        COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hmd_under_wm.sh ${mode} $<TARGET_FILE:riftlab>
                ${PROJECT_SOURCE_DIR}/scripts/x-two-monitors.sh ${CMAKE_CURRENT_BINARY_DIR}/out/hmd_under_wm_${mode})
    set_tests_properties(riftlab_hmd_under_wm_${mode} PROPERTIES
        LABELS "gl" RESOURCE_LOCK x_server SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
