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
    std::unique_ptr<Scene> scene(new Scene());
    scene->description_ = description;
    scene->program_ = std::move(*program);
    scene->u_clip_from_world_ = uniformLocation(scene->program_, "u_clip_from_world");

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

void Scene::bind(const glm::mat4& clip_from_world) const {
    glUseProgram(program_.id());
    glUniformMatrix4fv(u_clip_from_world_, 1, GL_FALSE, glm::value_ptr(clip_from_world));
    glBindVertexArray(vao_.id());
}

void Scene::draw(const glm::mat4& clip_from_world) const {
    bind(clip_from_world);
    glDrawArrays(GL_TRIANGLES, 0, vertex_count_);
    glBindVertexArray(0);
}

bool Scene::drawBackToFront(const glm::mat4& clip_from_world, const glm::vec3& eye_world, float near_m) const {
    const auto order = painterOrder(description_, layout_, eye_world, near_m);
    if (!order) return false;
    glDisable(GL_DEPTH_TEST);
    bind(clip_from_world);
    glDrawArrays(GL_TRIANGLES, 0, layout_.background_vertices);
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
