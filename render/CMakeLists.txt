# riftlab_render: GL resources, stereo projection, distortion pass, scene. Draws into the framebuffer it is handed;
# does not know whether GLFW or OSMesa made the context.
#
# Targets:
#   riftlab_glad         the OpenGL 3.3 core loader, generated at build time with python3-glad (C, build tree only)
#   riftlab_render_math  pure GLM math (optics, per-eye projection, frame timing): no GL, unit-tested without a context
#   riftlab_render       the GL part (scene, distortion pass, timewarp, read-back, PNG)
find_package(glm REQUIRED)
find_program(RIFTLAB_GLAD_EXECUTABLE glad REQUIRED)
pkg_check_modules(RIFTLAB_STB REQUIRED IMPORTED_TARGET stb)

# --- GL loader (generated; --reproducible keeps glad off the network and the output stable) ---
set(RIFTLAB_GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
    OUTPUT ${RIFTLAB_GLAD_DIR}/src/gl.c ${RIFTLAB_GLAD_DIR}/include/glad/gl.h
    COMMAND ${RIFTLAB_GLAD_EXECUTABLE} --reproducible --quiet --api gl:core=3.3 --out-path ${RIFTLAB_GLAD_DIR} c
    COMMENT "Generating the OpenGL 3.3 core loader (glad)"
    VERBATIM)
add_library(riftlab_glad STATIC ${RIFTLAB_GLAD_DIR}/src/gl.c ${RIFTLAB_GLAD_DIR}/include/glad/gl.h)
target_include_directories(riftlab_glad SYSTEM PUBLIC ${RIFTLAB_GLAD_DIR}/include)
set_target_properties(riftlab_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(riftlab_glad PUBLIC ${CMAKE_DL_LIBS})

# --- pure math ---
add_library(riftlab_render_math STATIC
    optics.cpp
    stereo_math.cpp
    distortion_mesh.cpp
    lens_area.cpp
    frame_timing.cpp
    scene_description.cpp
)
target_include_directories(riftlab_render_math PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(riftlab_render_math PUBLIC cxx_std_20)
target_link_libraries(riftlab_render_math PUBLIC riftlab_base glm::glm PRIVATE riftlab_warnings)
# GLM: radians everywhere, depth -1..1 (OpenGL), no experimental warnings for gtx headers.
target_compile_definitions(riftlab_render_math PUBLIC GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)

# --- GL ---
add_library(riftlab_render STATIC
    gl_loader.cpp
    gl_objects.cpp
    scene.cpp
    renderer.cpp
    image.cpp
)
target_include_directories(riftlab_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_render PUBLIC riftlab_render_math riftlab_glad PRIVATE PkgConfig::RIFTLAB_STB riftlab_warnings)
# Run-time data (shaders/, assets/) is found at run time (render/data_dir.hpp): $RIFTLAB_DATA_DIR, else
# <executable>/../share/riftlab. The build tree gets that layout here: build/share/riftlab/{shaders,assets} link to
# the source checkout (copies where links cannot be made), so build/bin/riftlab runs like an installed one.
target_sources(riftlab_render PRIVATE data_dir.cpp)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/riftlab)
foreach(dir shaders assets)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${dir} ${PROJECT_BINARY_DIR}/share/riftlab/${dir} COPY_ON_ERROR SYMBOLIC)
endforeach()
