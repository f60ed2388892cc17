// loadScene / loadSceneMeshes read STL files through readStl (collision/obstacle.hpp).

#include <catch2/catch.hpp>
#include <cstdint>
#include <fstream>

#include "arcik/io/scene.hpp"

using namespace arcik;

TEST_CASE("loadScene reads mesh obstacles with their scale", "[scene][mesh]") {
  const Scene s = loadScene(std::string(ARCIK_SOURCE_DIR) + "/scenes/example_all_shapes.yaml");
  const Obstacle& o = s.obstacles.at(4);
  REQUIRE(o.type == ShapeType::Mesh);
  REQUIRE(o.mesh != nullptr);
  // scenes/meshes/cube20.stl: a 20 mm cube centred on its origin, 12 facets; scale 1.5.
  CHECK(o.mesh->triangles.size() == 12);
  CHECK(o.mesh->vertices.size() == 8);
  for (const Eigen::Vector3d& v : o.mesh->vertices) CHECK(v.cwiseAbs().isApprox(Eigen::Vector3d::Constant(15.0)));
  for (std::size_t i = 0; i < s.obstacles.size(); ++i)
    if (i != 4) CHECK(s.obstacles[i].mesh == nullptr);
}

TEST_CASE("a mesh file that is not an STL is a SceneError at its file key", "[scene][mesh]") {
  const std::string bad = std::string(ARCIK_BINARY_DIR) + "/not_an_stl.stl";
  std::ofstream(bad) << "not an stl";
  Scene s = parseScene("robot: {preset: dcm_s_cdcr}\n"
                       "obstacles:\n"
                       "  - {type: mesh, file: " + bad + "}\n"
                       "goal: {position: [0, 0, 300]}\n",
                       "inline.yaml");
  try {
    loadSceneMeshes(s);
    FAIL("no SceneError");
  } catch (const SceneError& e) {
    CHECK(e.line() == 3);
    CHECK(e.column() == 24);
    CHECK(e.key() == "obstacles[0].file");
  }
}


TEST_CASE("E26 a scene's mesh keeps every ASCII solid; a miscounted binary STL is refused", "[scene][mesh]") {
  // Two solids: a plate in the robot's path and a small one elsewhere. With only the first kept,
  // the plate vanished and the straight start was called collision-free.
  const std::string dir = std::string(ARCIK_BINARY_DIR) + "/";
  std::ofstream(dir + "two_solids.stl")
      << "solid far\nfacet normal 0 0 1\n outer loop\n  vertex 500 500 0\n  vertex 510 500 0\n  vertex 500 510 0\n"
         " endloop\nendfacet\nendsolid far\n"
         "solid plate\nfacet normal 0 0 1\n outer loop\n  vertex -50 -50 100\n  vertex 50 -50 100\n  vertex 0 50 100\n"
         " endloop\nendfacet\nendsolid plate\n";
  const std::string head = "robot: {preset: dcm_s_cdcr}\ngoal: {position: [0, 0, 300]}\nobstacles:\n  - {type: mesh, file: ";
  Scene s = parseScene(head + dir + "two_solids.stl}\n", "inline.yaml");
  loadSceneMeshes(s);
  REQUIRE(s.obstacles[0].mesh != nullptr);
  CHECK(s.obstacles[0].mesh->triangles.size() == 2);
  // A binary file announcing 1 triangle but holding 2.
  std::string bin(80, ' ');
  const std::uint32_t one = 1;
  bin.append(reinterpret_cast<const char*>(&one), 4);
  for (int t = 0; t < 2; ++t) {
    const float f[12] = {0, 0, 1, 0, 0, 100, 10, 0, 100, 0, 10, 100};
    bin.append(reinterpret_cast<const char*>(f), sizeof f);
    bin.append(2, '\0');
  }
  std::ofstream(dir + "miscounted.stl", std::ios::binary) << bin;
  Scene m = parseScene(head + dir + "miscounted.stl}\n", "inline.yaml");
  try {
    loadSceneMeshes(m);
    FAIL("no SceneError");
  } catch (const SceneError& e) {
    CHECK(e.key() == "obstacles[0].file");
    CHECK(e.line() == 4);
    CHECK_THAT(e.message(), Catch::Contains("announces 1 triangles (134 bytes) but the file has 184 bytes (2 triangles)"));
  }
}
