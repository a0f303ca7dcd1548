// The OpenGL 3.3 core API as riftlab loads it (glad, generated at build time). Include this instead of <GL/gl.h>.
#pragma once

#include <glad/gl.h>
