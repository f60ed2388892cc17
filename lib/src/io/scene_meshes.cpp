// The part of scene loading that reads mesh files. It is apart from scene.cpp because it needs
// readStl (collision): scene parsing itself depends on no collision code.

#include <memory>

#include "arcik/collision/obstacle.hpp"
#include "arcik/io/scene.hpp"
#include "io/scene_internal.hpp"

namespace arcik {

void loadSceneMeshes(Scene& scene) {
  for (const SceneMeshFile& m : scene.meshes) {
    const std::string key = "obstacles[" + std::to_string(m.obstacle) + "].file";
    std::shared_ptr<const TriangleMesh> mesh;
    try {
      mesh = std::make_shared<const TriangleMesh>(readStl(m.path, m.scale));
    } catch (const SceneError&) {
      throw;
    } catch (const Error& e) {
      throw scene.errorAt(key, e.what());
    }
    if (mesh->triangles.empty()) throw scene.errorAt(key, "mesh file '" + m.path + "' has no triangles");
    scene.obstacles.at(m.obstacle).mesh = std::move(mesh);
    detail::validateSceneObstacle(scene, m.obstacle);
  }
}

Scene loadScene(const std::string& path) {
  Scene scene = parseSceneFile(path);
  loadSceneMeshes(scene);
  return scene;
}

}  // namespace arcik
