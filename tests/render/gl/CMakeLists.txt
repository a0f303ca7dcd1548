# OSMesa golden-image tests (label gl): the stereo renderer at 320 x 200 compared with PNGs in golden/, and the
# shader checked against the C++ distortion model. Headless (llvmpipe), no GPU or display needed.
# RIFTLAB_UPDATE_GOLDEN=1 rewrites the goldens; on failure actual and diff images go to the build folder.
if(NOT RIFTLAB_GL_TESTS)
    message(STATUS "riftlab: RIFTLAB_GL_TESTS is OFF: the OSMesa golden-image tests are left out")
    return()
endif()
riftlab_add_tests(render_gl_tests
    LABELS "gl"
    SOURCES test_golden_scene.cpp image_compare.cpp
    LIBS riftlab_app_platform riftlab_render)
target_compile_definitions(render_gl_tests PRIVATE
    RIFTLAB_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    RIFTLAB_GOLDEN_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/golden_out")

# riftlab_golden_compare: the golden comparison as a command, for the installed-package check
# (scripts/ci/package_check.sh). Checked here both ways: a golden matches itself, two different goldens do not.
add_executable(riftlab_golden_compare golden_compare.cpp image_compare.cpp)
target_link_libraries(riftlab_golden_compare PRIVATE riftlab_render riftlab_warnings)
add_test(NAME golden_compare_tells_match_from_mismatch
    COMMAND sh -c [=["$0" "$1/ypr_30_-10_5.png" "$1/ypr_30_-10_5.png" | grep -q 'max_delta=0 .*: match$' &&
        { "$0" "$1/ypr_30_-10_5.png" "$1/yaw30.png"; test $? = 1; }]=]
        $<TARGET_FILE:riftlab_golden_compare> ${CMAKE_CURRENT_SOURCE_DIR}/golden)
set_tests_properties(golden_compare_tells_match_from_mismatch PROPERTIES LABELS "unit" TIMEOUT 60)

# The render benchmark runs (3 frames), exits 0 and prints the lines scripts read; its figures are not checked here
# (timings belong to Release benchmark runs, not to tests).
if(TARGET riftlab-bench)
    add_test(NAME bench_render_prints_its_figures
        COMMAND sh -c [=[out="$("$0" render --frames 3)" && printf '%s\n' "$out" &&
            printf '%s\n' "$out" | grep -Eq '^render_distortion_ms_median=[0-9.]+$' &&
            printf '%s\n' "$out" | grep -Eq '^render_frame_ms_median=[0-9.]+$']=] $<TARGET_FILE:riftlab-bench>)
    set_tests_properties(bench_render_prints_its_figures PROPERTIES LABELS "gl" TIMEOUT 120)
    # --csv writes one row per measured frame (header + 3 rows of 9 numbers); an unwritable path is an error (exit 1,
    # naming the path).
    add_test(NAME bench_render_writes_per_frame_csv
        COMMAND sh -c [=[f="$1/bench_render_frames.csv" && rm -f "$f" && "$0" render --frames 3 --csv "$f" >/dev/null &&
            head -n 1 "$f" | grep -q '^frame,t_s,scene_left_ms,' &&
            test "$(grep -Ec '^[0-9]+(,[0-9]+[.][0-9]+){8}$' "$f")" = 3 && test "$(wc -l < "$f")" = 4 &&
            { err="$("$0" render --frames 3 --csv "$1/no/such/dir/x.csv" 2>&1 >/dev/null)"; test $? = 1; } &&
            printf '%s\n' "$err" | grep -q 'no/such/dir/x.csv: cannot write']=]
            $<TARGET_FILE:riftlab-bench> ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(bench_render_writes_per_frame_csv PROPERTIES LABELS "gl" TIMEOUT 120)
endif()
