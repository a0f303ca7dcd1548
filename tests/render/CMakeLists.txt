# GL-free render tests (label unit): optics constants, per-eye projection and view, distortion mapping, timewarp
# math, frame timing, scene description. No context needed.
riftlab_add_tests(render_math_tests
    LABELS "unit"
    SOURCES test_stereo_math.cpp test_distortion_pass.cpp test_lens_area.cpp test_frame_timing.cpp test_scene_description.cpp
    LIBS riftlab_render_math)
# The renderer's optics from a DK1's display report (through the DK1 emulator and the device code) and the fallback
# to the DK1 defaults (label unit; needs the app's sources, so a target of its own).
riftlab_add_tests(render_display_tests
    LABELS "unit"
    SOURCES test_display_report.cpp
    LIBS riftlab_app_cli)
# The OSMesa golden-image tests (label gl).
add_subdirectory(gl)
