# App tests. unit: config file (round trip, every validation error), progress bar, plot series, calibration wizard,
# --source parsing. gl: `riftlab demo` headless (frames, CSV), the tuning UI golden image, and under Xvfb a real
# window whose screenshot (imagemagick `import -window root`) must show the stereo scene and the panels.
riftlab_add_tests(riftlab_app_tests LABELS "unit"
    SOURCES test_config.cpp test_progress.cpp test_ui_model.cpp test_source.cpp test_parallel_eval.cpp
    LIBS riftlab_app_lib)

if(NOT RIFTLAB_GL_TESTS)
    message(STATUS "riftlab: RIFTLAB_GL_TESTS is OFF: the demo and UI screenshot tests are left out")
    return()
endif()
find_program(RIFTLAB_XVFB_RUN xvfb-run)
find_program(RIFTLAB_IMPORT import)
set(app_gl_sources test_demo_headless.cpp test_ui_golden.cpp screenshot_checks.cpp ../render_gl/image_compare.cpp)
if(RIFTLAB_XVFB_RUN AND RIFTLAB_IMPORT)
    list(APPEND app_gl_sources test_demo_window.cpp)
else()
    message(STATUS "riftlab: xvfb-run or import (imagemagick) missing: the windowed demo test is left out "
                   "(scripts/setup.sh installs both)")
endif()
riftlab_add_tests(riftlab_app_gl_tests LABELS "gl"
    SOURCES ${app_gl_sources}
    LIBS riftlab_app_lib)
add_dependencies(riftlab_app_gl_tests riftlab)
target_compile_definitions(riftlab_app_gl_tests PRIVATE
    RIFTLAB_BIN="$<TARGET_FILE:riftlab>"
    RIFTLAB_XVFB_RUN="${RIFTLAB_XVFB_RUN}"
    RIFTLAB_IMPORT="${RIFTLAB_IMPORT}"
    RIFTLAB_APP_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    RIFTLAB_APP_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")
