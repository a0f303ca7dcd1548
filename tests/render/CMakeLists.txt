# GL-free render tests (label unit): optics constants, per-eye projection and view, distortion mapping, timewarp
# math, frame timing, scene description. No context needed.
riftlab_add_tests(render_math_tests
    LABELS "unit"
    SOURCES test_stereo_math.cpp test_distortion_pass.cpp test_frame_timing.cpp test_scene_description.cpp
    LIBS riftlab_render_math)
