// The test scene on the GPU: loads the description (assets/scene.txt), uploads its triangles, draws them with the
// scene shaders for a given clip_from_world. Needs a current GL context.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <string>

#include "base/expected.hpp"
#include "render/gl_objects.hpp"
#include "render/scene_description.hpp"

namespace riftlab::render {

// Reads and parses a scene file. Errors: kNotFound, kParse (with file:line).
Expected<SceneDescription> loadSceneDescription(const std::string& path);

class Scene {
public:
    // Builds the mesh and compiles shader_dir/scene.vert + scene.frag.
    static Expected<std::unique_ptr<Scene>> create(const SceneDescription& description, const std::string& shader_dir);

    // Draws into the bound framebuffer and viewport with the depth test (the caller clears colour and depth).
    void draw(const glm::mat4& clip_from_world) const;
    // Without a depth buffer, back to front (see SceneLayout): true when it drew; false when the painter's order is
    // not exact from eye_world (outside the room, within near_m of an object): then the caller clears colour and depth
    // and uses draw(). It clears the bound framebuffer's colour itself (within the scissor, if on) with the colour of
    // the floor or the ceiling, whichever the view sees more of, and leaves that face out: from inside the room its
    // faces cover every pixel and none hides another, so the picture is the same, and llvmpipe's clear costs less
    // than shading the face (scene pass -19 %). Leaves the depth test off and back-face culling off.
    bool drawBackToFront(const glm::mat4& clip_from_world, const glm::vec3& eye_world, float near_m) const;
    // Which room face drawBackToFront leaves out for this view: 0 the floor, 1 the ceiling, -1 none (the eye within 4
    // near_m of a room face, where the near plane's corners could cut it open).
    int faceLeftOut(const glm::mat4& clip_from_world, const glm::vec3& eye_world, float near_m) const;
    const SceneLayout& layout() const { return layout_; }

    const SceneDescription& description() const { return description_; }
    int triangleCount() const { return vertex_count_ / 3; }

private:
    Scene() = default;
    // Binds the vertex array and draws the background, vertices [0, layout_.background_vertices), in its order: the
    // walls' gradient with the interpolating program, the rest flat, without face_left_out (faceLeftOut's numbering).
    // Leaves the flat program bound.
    void drawBackground(const glm::mat4& clip_from_world, int face_left_out = -1) const;
    void use(const GlProgram& program, GLint clip_location, const glm::mat4& clip_from_world) const;
    SceneDescription description_;
    SceneLayout layout_;
    GlProgram program_;       // scene.vert/frag: colour interpolated (the walls' gradient)
    GlProgram program_flat_;  // the same with FLAT: one colour per triangle, everything else
    GlVertexArray vao_;
    GlBuffer vbo_;
    GLint u_clip_from_world_ = -1, u_clip_from_world_flat_ = -1;
    int vertex_count_ = 0;
};

}  // namespace riftlab::render
