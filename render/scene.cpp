#include "render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <glm/gtc/type_ptr.hpp>

#include "render/text_file.hpp"

namespace riftlab::render {

Expected<SceneDescription> loadSceneDescription(const std::string& path) {
    Expected<std::string> text = readTextInput(path, "scene file");
    if (!text) return text.error();
    return parseSceneDescription(*text, path);
}

Expected<std::unique_ptr<Scene>> Scene::create(const SceneDescription& description, const std::string& shader_dir) {
    auto program = loadProgram(shader_dir, "scene.vert", "scene.frag");
    if (!program) return program.error();
    auto program_flat = loadProgram(shader_dir, "scene.vert", "scene.frag", "#define FLAT 1\n");
    if (!program_flat) return program_flat.error();
    std::unique_ptr<Scene> scene(new Scene());
    scene->description_ = description;
    scene->program_ = std::move(*program);
    scene->program_flat_ = std::move(*program_flat);
    scene->u_clip_from_world_ = uniformLocation(scene->program_, "u_clip_from_world");
    scene->u_clip_from_world_flat_ = uniformLocation(scene->program_flat_, "u_clip_from_world");

    const std::vector<SceneVertex> vertices = buildSceneTriangles(description);
    scene->layout_ = sceneLayout(description);
    scene->vertex_count_ = static_cast<int>(vertices.size());
    scene->vao_ = makeVertexArray();
    scene->vbo_ = makeBuffer();
    glBindVertexArray(scene->vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, scene->vbo_.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(SceneVertex)), vertices.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(SceneVertex),
                          reinterpret_cast<const void*>(offsetof(SceneVertex, position_world)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(SceneVertex),
                          reinterpret_cast<const void*>(offsetof(SceneVertex, color)));
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    return scene;
}

void Scene::use(const GlProgram& program, GLint clip_location, const glm::mat4& clip_from_world) const {
    glUseProgram(program.id());
    glUniformMatrix4fv(clip_location, 1, GL_FALSE, glm::value_ptr(clip_from_world));
}

void Scene::drawBackground(const glm::mat4& clip_from_world, int face_left_out) const {
    glBindVertexArray(vao_.id());
    const int g0 = layout_.gradient_first_vertex, g1 = g0 + layout_.gradient_vertex_count;
    use(program_flat_, u_clip_from_world_flat_, clip_from_world);
    // [0, g0) flat, less the face left out (6 vertices).
    const int skip = face_left_out == 0   ? layout_.floor_first_vertex
                     : face_left_out == 1 ? layout_.ceiling_first_vertex
                                          : g0;
    const int skip_end = std::min(g0, skip + 6);
    if (skip > 0) glDrawArrays(GL_TRIANGLES, 0, skip);
    if (g0 > skip_end) glDrawArrays(GL_TRIANGLES, skip_end, g0 - skip_end);
    if (g1 > g0) {
        use(program_, u_clip_from_world_, clip_from_world);
        glDrawArrays(GL_TRIANGLES, g0, g1 - g0);
        use(program_flat_, u_clip_from_world_flat_, clip_from_world);
    }
    if (layout_.background_vertices > g1) glDrawArrays(GL_TRIANGLES, g1, layout_.background_vertices - g1);
}

void Scene::draw(const glm::mat4& clip_from_world) const {
    drawBackground(clip_from_world);
    if (vertex_count_ > layout_.background_vertices) {
        glDrawArrays(GL_TRIANGLES, layout_.background_vertices, vertex_count_ - layout_.background_vertices);
    }
    glBindVertexArray(0);
}

int Scene::faceLeftOut(const glm::mat4& clip_from_world, const glm::vec3& eye_world, float near_m) const {
    const float r = description_.room_half_size_m, h = description_.room_height_m;
    // The near plane's corners lie within 3 near_m of the eye for the DK1's 126 deg field of view.
    const float margin = 4.0f * near_m;
    if (!(std::abs(eye_world.x) < r - margin && std::abs(eye_world.z) < r - margin && eye_world.y > margin &&
          eye_world.y < h - margin)) {
        return -1;
    }
    // Rays through a 9 x 9 grid over the view: which of the two faces they meet before the walls.
    const glm::mat4 world_from_clip = glm::inverse(clip_from_world);
    int floor = 0, ceiling = 0;
    for (int i = 0; i < 9; ++i) {
        for (int j = 0; j < 9; ++j) {
            const glm::vec2 ndc(-1.0f + (2.0f * static_cast<float>(i) + 1.0f) / 9.0f,
                                -1.0f + (2.0f * static_cast<float>(j) + 1.0f) / 9.0f);
            const glm::vec4 a = world_from_clip * glm::vec4(ndc, -1.0f, 1.0f);
            const glm::vec4 b = world_from_clip * glm::vec4(ndc, 0.0f, 1.0f);
            const glm::vec3 dir = glm::vec3(b) / b.w - glm::vec3(a) / a.w;
            if (dir.y == 0.0f) continue;
            const float t = ((dir.y < 0.0f ? 0.0f : h) - eye_world.y) / dir.y;
            const glm::vec3 hit = eye_world + t * dir;
            if (std::abs(hit.x) <= r && std::abs(hit.z) <= r) ++(dir.y < 0.0f ? floor : ceiling);
        }
    }
    return floor >= ceiling ? 0 : 1;
}

bool Scene::drawBackToFront(const glm::mat4& clip_from_world, const glm::vec3& eye_world, float near_m) const {
    const auto order = painterOrder(description_, layout_, eye_world, near_m);
    if (!order) return false;
    const int left_out = faceLeftOut(clip_from_world, eye_world, near_m);
    const glm::vec3 c = left_out == 0   ? description_.floor_color
                        : left_out == 1 ? description_.ceiling_color
                                        : description_.clear_color;
    glClearColor(c.r, c.g, c.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    drawBackground(clip_from_world, left_out);
    glFrontFace(GL_CCW);
    glCullFace(GL_BACK);
    for (int i : *order) {
        const SceneObject& o = layout_.objects[static_cast<size_t>(i)];
        if (o.closed)
            glEnable(GL_CULL_FACE);
        else
            glDisable(GL_CULL_FACE);
        glDrawArrays(GL_TRIANGLES, o.first_vertex, o.vertex_count);
    }
    glDisable(GL_CULL_FACE);
    glBindVertexArray(0);
    return true;
}

}  // namespace riftlab::render
