# riftlab_render: GL resources, stereo projection, distortion pass, scene. Draws into the framebuffer it is handed;
# does not know whether GLFW or OSMesa made the context.
