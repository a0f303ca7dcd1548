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
    LIBS riftlab_platform riftlab_render)
target_compile_definitions(render_gl_tests PRIVATE
    RIFTLAB_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    RIFTLAB_GOLDEN_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/golden_out")
