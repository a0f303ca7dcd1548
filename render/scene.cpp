#include "render/scene.hpp"

#include <cstddef>
#include <fstream>
#include <sstream>

#include <glm/gtc/type_ptr.hpp>

namespace riftlab::render {

Expected<SceneDescription> loadSceneDescription(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(ErrorCode::kNotFound, path + ": cannot open scene file");
    std::ostringstream s;
    s << in.rdbuf();
    return parseSceneDescription(s.str(), path);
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

void Scene::drawBackground(const glm::mat4& clip_from_world) const {
    glBindVertexArray(vao_.id());
    const int g0 = layout_.gradient_first_vertex, g1 = g0 + layout_.gradient_vertex_count;
    use(program_flat_, u_clip_from_world_flat_, clip_from_world);
    if (g0 > 0) glDrawArrays(GL_TRIANGLES, 0, g0);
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

bool Scene::drawBackToFront(const glm::mat4& clip_from_world, const glm::vec3& eye_world, float near_m) const {
    const auto order = painterOrder(description_, layout_, eye_world, near_m);
    if (!order) return false;
    glDisable(GL_DEPTH_TEST);
    drawBackground(clip_from_world);
    glFrontFace(GL_CCW);
    glCullFace(GL_BACK);
    for (int i : *order) {
        const SceneObject& o = layout_.objects[static_cast<size_t>(i)];
        if (o.closed) glEnable(GL_CULL_FACE);
        else glDisable(GL_CULL_FACE);
        glDrawArrays(GL_TRIANGLES, o.first_vertex, o.vertex_count);
    }
    glDisable(GL_CULL_FACE);
    glBindVertexArray(0);
    return true;
}

}  // namespace riftlab::render
