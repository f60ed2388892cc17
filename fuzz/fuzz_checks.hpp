#pragma once
// What the fuzz harnesses check on one input, shared with the Catch regression test
// (tests/fuzz/test_fuzz_regressions.cpp) that replays fuzz/regressions/.
//
// Each function returns normally when arcik answered the input as documented: a value, or an
// arcik::Error (caught here). A broken promise throws std::logic_error; any other exception
// escapes. In a harness both end in libFuzzer's "uncaught exception" report; in the test
// they fail the CHECK_NOTHROW.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "../lib/src/collision/segment_distance.hpp"
#include "../tests/support/mesh_reference.hpp"
#include "arcik/collision/collision_world.hpp"
#include "arcik/collision/obstacle.hpp"
#include "arcik/errors.hpp"
#include "arcik/io/scene.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"

namespace arcik::fuzz {

// YAML text -> parseScene; a parsed scene then goes through what every program does next
// (tip position at the start, a collision world over its primitive obstacles, clearance at the
// start), which must also give a value or an arcik::Error, never a NaN.
inline void checkScene(const std::string& text) {
  try {
    // A display name without a directory: relative mesh paths resolve against the working
    // directory and are only checked to exist (parseScene reads no mesh).
    const Scene scene = parseScene(text, "fuzz.yaml");
    if (!tipPosition(scene.robot, scene.start).allFinite())
      throw std::logic_error("a parsed scene's start has a non-finite tip");
    std::vector<Obstacle> primitives;
    for (const Obstacle& o : scene.obstacles)
      if (o.type != ShapeType::Mesh) primitives.push_back(o);
    auto world = std::make_shared<const CollisionWorld>(std::move(primitives));
    const CollisionChecker checker(scene.robot, world, scene.collision);
    CollisionChecker::Scratch scratch = checker.makeScratch();
    if (std::isnan(checker.clearance(scene.start, scratch)))
      throw std::logic_error("NaN clearance at a parsed scene's start");
  } catch (const Error&) {
    // The documented answer to a bad scene.
  }
}

// Bytes -> parseStl (the memory form of readStl): a mesh that Obstacle::validate accepts, with
// no degenerate triangle, or an arcik::Error.
inline void checkStl(const std::string& bytes) {
  try {
    auto mesh = std::make_shared<const TriangleMesh>(parseStl(bytes, "fuzz.stl"));
    if (mesh->triangles.empty()) throw std::logic_error("parseStl returned an empty mesh");
    for (const auto& t : mesh->triangles)
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) throw std::logic_error("parseStl kept a degenerate triangle");
    try {
      Obstacle::fromMesh(Eigen::Isometry3d::Identity(), mesh).validate();
    } catch (const Error& e) {
      throw std::logic_error(std::string("parseStl returned a mesh validate() rejects: ") + e.what());
    }
  } catch (const Error&) {
    // The documented answer to a bad file.
  }
}

// Bytes -> a mesh obstacle and configurations of the paper robot (dcmSCdcr), through the
// checker's clearance, inCollision and per-capsule clearances; each must agree with brute force
// over every capsule and triangle (the library's exact kernel, bit for bit up to 1e-12, and the
// independent reference of tests/support/mesh_reference.hpp for the nearest capsule), and
// nothing may abort. Layout (missing bytes read as 0):
//   [0] options: bit 0 STL mode (the rest is an STL file for parseStl, straight configuration),
//       bit 1 self-collision, bits 2-4 capsules_per_section - 1, bit 5 a rotated mesh pose
//   then per variable 2 bytes (little endian, / 65536) -> within the bounds (0x8000: the middle,
//       exactly 0 for symmetric bounds), for configurations q0 and q1
//   [k] vertex count - 1 (mod 16); per vertex 1 selector byte: < 96 an endpoint of a capsule of
//       q0's chain (exactly), else 3 x int16 coordinates / 64 mm plus the selector's offset
//   [k] triangle count - 1 (mod 32); per triangle 3 index bytes (mod the vertex count; repeated
//       indices make degenerate triangles)
inline void checkMesh(const std::string& bytes) {
  std::size_t at = 0;
  auto byte = [&]() -> std::uint8_t { return at < bytes.size() ? static_cast<std::uint8_t>(bytes[at++]) : 0; };
  const std::uint8_t flags = byte();
  const bool stl_mode = flags & 1, rotated = flags & 32;
  CollisionOptions options;
  options.self_collision = flags & 2;
  options.capsules_per_section = 1 + ((flags >> 2) & 7);
  const Robot robot = dcmSCdcr();
  std::vector<Eigen::VectorXd> qs;
  if (stl_mode) {
    qs.push_back(robot.straightConfiguration());
  } else {
    for (int k = 0; k < 2; ++k) {
      Eigen::VectorXd q(robot.numVariables());
      for (int v = 0; v < q.size(); ++v) {
        const int raw = byte() | (byte() << 8);
        q[v] = robot.lowerBounds()[v] + (robot.upperBounds()[v] - robot.lowerBounds()[v]) * (raw / 65536.0);
      }
      qs.push_back(q);
    }
  }
  auto mesh = std::make_shared<TriangleMesh>();
  if (stl_mode) {
    try {
      *mesh = parseStl(bytes.substr(1), "fuzz.stl");
    } catch (const Error&) {
      return;  // the STL harness checks the reader's answers
    }
  } else {
    const std::vector<Capsule> chain = capsuleChain(robot, qs[0], options.capsules_per_section);
    const int nv = 1 + byte() % 16;
    for (int v = 0; v < nv; ++v) {
      const std::uint8_t sel = byte();
      if (sel < 96) {
        const Capsule& c = chain[static_cast<std::size_t>(sel / 2) % chain.size()];
        mesh->vertices.push_back(sel % 2 ? c.b : c.a);
      } else {
        Eigen::Vector3d p;
        for (int i = 0; i < 3; ++i) p[i] = static_cast<std::int16_t>(byte() | (byte() << 8)) / 64.0;
        mesh->vertices.push_back(p + Eigen::Vector3d::Constant((sel - 96) / 16.0));
      }
    }
    const int nt = 1 + byte() % 32;
    for (int t = 0; t < nt; ++t) {
      const int a = byte() % nv, b = byte() % nv, c = byte() % nv;
      mesh->triangles.emplace_back(a, b, c);
    }
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (rotated) {
    pose.linear() = rotationFromRpy(Eigen::Vector3d(0.3, -1.1, 2.0));
    pose.translation() = Eigen::Vector3d(5, -7, 60);
  }
  const Obstacle obstacle = Obstacle::fromMesh(pose, mesh);
  auto world = std::make_shared<const CollisionWorld>(std::vector<Obstacle>{obstacle});
  const CollisionChecker checker(robot, world, options);
  CollisionChecker::Scratch scratch = checker.makeScratch();
  std::vector<double> per_capsule;
  const Eigen::Isometry3d inverse = pose.inverse();
  double scale = 1000.0;  // the robot's reach, and the mesh's extent: the reference's tolerance
  for (const auto& v : mesh->vertices) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  for (const Eigen::VectorXd& q : qs) {
    const std::vector<Capsule> caps = capsuleChain(robot, q, options.capsules_per_section);
    // Brute force: every capsule against every triangle (mesh frame, as the library), and every
    // pair the exclusion rule checks.
    std::vector<double> brute(caps.size(), std::numeric_limits<double>::infinity());
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < caps.size(); ++i) {
      double best2 = std::numeric_limits<double>::infinity();
      for (const auto& t : mesh->triangles) {
        Eigen::Vector3d s, u;
        best2 = std::min(best2, detail::closestSegmentTriangle(
                                    inverse * caps[i].a, inverse * caps[i].b, mesh->vertices[static_cast<std::size_t>(t[0])],
                                    mesh->vertices[static_cast<std::size_t>(t[1])],
                                    mesh->vertices[static_cast<std::size_t>(t[2])], s, u));
      }
      brute[i] = std::sqrt(best2) - caps[i].radius;
      if (brute[i] < brute[nearest]) nearest = i;
    }
    // The kernel against the independent reference, for the nearest capsule and the base's.
    for (const std::size_t i : {nearest, std::size_t{0}}) {
      const double ref = reference::capsuleMeshDistance(caps[i], obstacle);
      if (!(std::abs(ref - brute[i]) <= 1e-9 * scale))
        throw std::logic_error("segment-triangle kernel " + std::to_string(brute[i]) + " != reference " +
                               std::to_string(ref) + " (capsule " + std::to_string(i) + ")");
    }
    for (int i = 0; i < checker.numCapsules(); ++i)
      for (int j = i + 1; j < checker.numCapsules(); ++j)
        if (checker.selfPairChecked(i, j)) {
          const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
          const double x = CollisionChecker::capsuleDistance(caps[a], caps[b]).distance;
          brute[a] = std::min(brute[a], x);
          brute[b] = std::min(brute[b], x);
        }
    const double min_brute = *std::min_element(brute.begin(), brute.end());
    auto near = [](double x, double y) { return x == y || std::abs(x - y) <= 1e-12 * (1.0 + std::abs(y)); };
    const double clearance = checker.clearance(q, scratch);
    if (std::isnan(clearance) || !near(clearance, min_brute))
      throw std::logic_error("clearance " + std::to_string(clearance) + " != brute force " + std::to_string(min_brute));
    if (checker.inCollision(q, scratch) != (clearance <= 0.0))
      throw std::logic_error("inCollision disagrees with the clearance " + std::to_string(clearance));
    checker.capsuleClearances(q, scratch, options.safety_margin, per_capsule);
    for (std::size_t i = 0; i < caps.size(); ++i) {
      const double want = brute[i] < options.safety_margin ? brute[i] : std::numeric_limits<double>::infinity();
      if (!near(per_capsule[i], want))
        throw std::logic_error("capsuleClearances[" + std::to_string(i) + "] " + std::to_string(per_capsule[i]) +
                               " != brute force " + std::to_string(want));
    }
  }
}

}  // namespace arcik::fuzz
