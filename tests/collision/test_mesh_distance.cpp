// Capsule-mesh distances: the library's exact segment-triangle kernel and its BVH traversal
// against brute force over every triangle, adversarial contacts (a vertex exactly on a capsule
// end: libccd's GJK aborted there), and the whole checker with the paper robot over floor plates.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "../../lib/src/collision/segment_distance.hpp"
#include "arcik/cost/collision_penalty.hpp"
#include "arcik/collision/collision_world.hpp"
#include "arcik/model/presets.hpp"
#include "collision/collision_test_util.hpp"
#include "support/mesh_reference.hpp"

using namespace arcik;
using namespace arcik::testing;

namespace {

using V = Eigen::Vector3d;

// Random capsules and configurations per test; Debug and sanitizer builds (CI's ASan stage runs
// this file too) take a fifth, the adversarial cases all the same.
#ifdef NDEBUG
constexpr int kThin = 1;
#else
constexpr int kThin = 5;
#endif

// The kernel's distance, checked for its witness points on the way: s on the segment, t on the
// triangle, |s - t|^2 the value returned.
double kernelDistance(const V& p, const V& q, const V& a, const V& b, const V& c) {
  V s, t;
  const double d2 = detail::closestSegmentTriangle(p, q, a, b, c, s, t);
  const double scale = 1.0 + std::max({p.norm(), q.norm(), a.norm(), b.norm(), c.norm()});
  CHECK(reference::pointSegmentDistance(s, p, q) <= 1e-12 * scale);
  CHECK(reference::pointTriangleDistance(t, a, b, c) <= 1e-12 * scale);
  CHECK((s - t).squaredNorm() == d2);
  return std::sqrt(d2);
}

void checkAgainstReference(const V& p, const V& q, const V& a, const V& b, const V& c) {
  const double scale = 1.0 + std::max({p.norm(), q.norm(), a.norm(), b.norm(), c.norm()});
  const double got = kernelDistance(p, q, a, b, c), want = reference::segmentTriangleDistance(p, q, a, b, c);
  INFO("p " << p.transpose() << " q " << q.transpose() << " tri " << a.transpose() << " | " << b.transpose() << " | "
            << c.transpose());
  CHECK(got == Approx(want).margin(1e-9 * scale));
}

std::shared_ptr<TriangleMesh> plate(const V& corner, double side) {
  auto m = std::make_shared<TriangleMesh>();
  m->vertices = {corner, corner + V(side, 0, 0), corner + V(side, side, 0), corner + V(0, side, 0)};
  m->triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// A soup of random triangles around the origin, with exact duplicates, degenerate triangles
// (repeated and collinear vertices) and slivers.
std::shared_ptr<TriangleMesh> soup(Rng& rng, int n, double extent) {
  auto m = std::make_shared<TriangleMesh>();
  for (int k = 0; k < n; ++k) {
    const V a = randomPoint(rng, -extent, extent);
    V b = a + randomPoint(rng, -0.3 * extent, 0.3 * extent), c = a + randomPoint(rng, -0.3 * extent, 0.3 * extent);
    switch (k % 7) {
      case 1: c = b; break;                                  // two equal corners
      case 2: c = a + 0.37 * (b - a); break;                 // collinear
      case 3: c = a + 0.5 * (b - a) + V(0, 0, 1e-9); break;  // sliver
      case 4: b = c = a; break;                              // a point
      default: break;
    }
    const int i = static_cast<int>(m->vertices.size());
    m->vertices.insert(m->vertices.end(), {a, b, c});
    m->triangles.emplace_back(i, i + 1, i + 2);
    if (k % 11 == 0) m->triangles.emplace_back(i, i + 1, i + 2);  // duplicate
  }
  return m;
}

}  // namespace

TEST_CASE("segment-triangle distance equals a brute-force reference", "[collision][mesh]") {
  Rng rng(77);
  for (int k = 0; k < 3000; ++k) {
    const double s = k % 3 == 0 ? 1.0 : k % 3 == 1 ? 30.0 : 500.0;
    const V a = randomPoint(rng, -s, s), b = randomPoint(rng, -s, s), c = randomPoint(rng, -s, s);
    const V p = randomPoint(rng, -s, s);
    const V q = k % 10 == 0 ? p : V(p + randomPoint(rng, -s, s));  // every 10th: zero length
    checkAgainstReference(p, q, a, b, c);
  }
  const V a(0, 0, 0), b(10, 0, 0), c(0, 10, 0);
  SECTION("a vertex exactly on a segment end") {
    CHECK(kernelDistance(a, V(3, 4, 5), a, b, c) == 0.0);
    CHECK(kernelDistance(V(-3, 4, 5), b, a, b, c) == 0.0);
    CHECK(kernelDistance(c, c, a, b, c) == 0.0);  // zero-length segment on a vertex
    checkAgainstReference(V(0, 0, 90), V(0, 0, 180), V(0, 0, 90), V(50, 0, 90), V(0, 50, 90));
  }
  SECTION("an edge collinear with the segment") {
    CHECK(kernelDistance(V(-5, 0, 0), V(5, 0, 0), a, b, c) == 0.0);  // overlapping
    CHECK(kernelDistance(V(12, 0, 0), V(20, 0, 0), a, b, c) == Approx(2.0).margin(1e-12));
    CHECK(kernelDistance(V(-8, 0, 0), V(-3, 0, 0), a, b, c) == Approx(3.0).margin(1e-12));
    checkAgainstReference(V(3, 0, 0), V(7, 0, 0), a, b, c);
  }
  SECTION("a segment parallel to a face, and in its plane") {
    CHECK(kernelDistance(V(1, 1, 2), V(3, 2, 2), a, b, c) == Approx(2.0).margin(1e-12));
    CHECK(kernelDistance(V(1, 1, 0), V(3, 2, 0), a, b, c) == Approx(0.0).margin(1e-12));   // inside, in the plane
    CHECK(kernelDistance(V(-1, -1, 0), V(12, 1, 0), a, b, c) == Approx(0.0).margin(1e-12));  // crossing edges
    CHECK(kernelDistance(V(8, 8, 0), V(12, 12, 0), a, b, c) == Approx(std::sqrt(2.0) * 3).margin(1e-12));
    checkAgainstReference(V(8, 8, 0), V(12, 12, 0), a, b, c);
    checkAgainstReference(V(-4, 20, 1e-12), V(20, -4, -1e-12), a, b, c);
  }
  SECTION("a segment crossing a face") {
    CHECK(kernelDistance(V(2, 2, -5), V(2, 2, 5), a, b, c) == Approx(0.0).margin(1e-12));
    CHECK(kernelDistance(V(2, 2, -5), V(3, 1, 7), a, b, c) == Approx(0.0).margin(1e-12));
    CHECK(kernelDistance(V(9, 9, -5), V(9, 9, 5), a, b, c) == Approx(std::sqrt(2.0) * 4).margin(1e-12));  // misses
    checkAgainstReference(V(9, 9, -5), V(9, 9, 5), a, b, c);
  }
  SECTION("degenerate triangles and slivers") {
    for (int k = 0; k < 500; ++k) {
      const V p = randomPoint(rng, -20, 20), q = p + randomPoint(rng, -20, 20);
      const V u = randomPoint(rng, -20, 20), v = randomPoint(rng, -20, 20);
      checkAgainstReference(p, q, u, u, v);                            // two equal corners
      checkAgainstReference(p, q, u, u, u);                            // a point
      checkAgainstReference(p, q, u, v, u + 0.3 * (v - u));            // collinear
      checkAgainstReference(p, q, u, v, u + 0.5 * (v - u) + V(0, 0, 1e-7));  // sliver
      checkAgainstReference(p, p, u, v, u + 0.5 * (v - u) + V(1e-9, 0, 0));
    }
  }
}

TEST_CASE("capsule-mesh distance equals brute force over every triangle", "[collision][mesh]") {
  Rng rng(5);
  std::vector<Obstacle> meshes = {
      Obstacle::fromMesh(at(V(5, -3, 7), V(0.3, -0.5, 1.2)), cubeMesh(V(20, 30, 40))),
      Obstacle::fromMesh(Eigen::Isometry3d::Identity(), plate(V(0, 0, 0), 100)),
      Obstacle::fromMesh(at(V(-10, 4, 2), V(1, 2, 3)), soup(rng, 300, 40)),
  };
  const CollisionWorld w(meshes);
  int hits = 0, zero = 0;
  const int n = 3000 / kThin;
  for (int k = 0; k < n; ++k) {
    const int i = k % 3;
    const V p = randomPoint(rng, -60, 60);
    // Every 4th capsule starts exactly on a vertex of the mesh (the case that aborted in libccd);
    // every 9th has length 0.
    const Obstacle& o = meshes[static_cast<std::size_t>(i)];
    const V start = k % 4 == 0 ? V(o.pose * o.mesh->vertices[rng.index(static_cast<int>(o.mesh->vertices.size()))]) : p;
    const V end = k % 9 == 0 ? start : V(start + randomPoint(rng, -15, 15));
    const Capsule cap = makeCapsule(start, end, rng.uniform(0, 6));
    INFO("k " << k << " mesh " << i);
    const PairDistance d = w.distance(cap, i);
    // Bit for bit the minimum of the kernel over every triangle in the mesh's frame (the pruning
    // never drops a nearer triangle)...
    const Eigen::Isometry3d inv = o.pose.inverse();
    double best2 = kInfinity;
    for (const auto& t : o.mesh->triangles) {
      V s, u;
      best2 = std::min(best2, detail::closestSegmentTriangle(inv * cap.a, inv * cap.b, o.mesh->vertices[t[0]],
                                                             o.mesh->vertices[t[1]], o.mesh->vertices[t[2]], s, u));
    }
    CHECK(d.distance == std::sqrt(best2) - cap.radius);
    // ...and the independent reference's value.
    CHECK(d.distance == Approx(reference::capsuleMeshDistance(cap, o)).margin(1e-9));
    CHECK(w.signedDistance(cap, i) == d.distance);
    CHECK(w.intersects(cap, i) == (d.distance <= 0.0));
    // Witness points: the mesh point is on the mesh, the robot point on the capsule's surface.
    CHECK(reference::capsuleMeshDistance(makeCapsule(d.on_other, d.on_other, 0.0), o) <= 1e-9);
    if (d.distance > 0) CHECK((d.on_robot - d.on_other).norm() == Approx(d.distance).margin(1e-9));
    hits += d.distance <= 0;
    zero += d.distance == -cap.radius;
  }
  CHECK(hits > n / 10);
  CHECK(zero > n / 10);  // the capsules starting on a vertex (a quarter), at least
}

TEST_CASE("the paper robot over floor plates: no abort, brute-force values", "[collision][mesh]") {
  // Plates with a corner at the base (an endpoint of the first capsule in every configuration)
  // and at (0, 0, 90), the end of the straight first section: libccd's GJK aborted on both.
  struct Case {
    const char* name;
    std::vector<Obstacle> obstacles;
  };
  const std::vector<Case> cases = {
      {"corner at the base", {Obstacle::fromMesh(Eigen::Isometry3d::Identity(), plate(V(0, 0, 0), 200))}},
      {"base plate, other side", {Obstacle::fromMesh(Eigen::Isometry3d::Identity(), plate(V(-200, -200, 0), 200))}},
      {"corner at (0, 0, 90)", {Obstacle::fromMesh(Eigen::Isometry3d::Identity(), plate(V(0, 0, 90), 150))}},
      {"both, and a sphere", {Obstacle::fromMesh(Eigen::Isometry3d::Identity(), plate(V(0, 0, 0), 200)),
                              Obstacle::fromMesh(Eigen::Isometry3d::Identity(), plate(V(0, 0, 90), 150)),
                              Obstacle::sphere(V(60, 0, 250), 20)}},
  };
  Rng rng(13);
  for (const Case& cs : cases)
    for (const double tube : {0.0, 5.0}) {
    const Robot robot = dcmSCdcr(tube);
    INFO(cs.name << ", tube radius " << tube);
    auto world = std::make_shared<CollisionWorld>(cs.obstacles);
    const bool base_plate = cs.obstacles[0].mesh->vertices[0] == V::Zero();
    for (bool self : {true, false}) {
      CollisionOptions opt;
      opt.self_collision = self;
      auto checker = std::make_shared<const CollisionChecker>(robot, world, opt);
      const CollisionPenalty penalty(checker);
      auto ts = penalty.makeScratch();
      auto s = checker->makeScratch();
      std::vector<double> d;
      Eigen::VectorXd res(checker->numCapsules());
      for (int t = 0; t < 80 / kThin; ++t) {
        const Eigen::VectorXd q = t == 0 ? robot.straightConfiguration() : randomConfig(robot, rng);
        INFO("configuration " << t);
        const std::vector<Capsule> caps = capsuleChain(robot, q, opt.capsules_per_section);
        // Per capsule: the library's pair distances (exact) and the independent references.
        std::vector<double> exact(caps.size(), kInfinity), brute(caps.size(), kInfinity);
        for (std::size_t i = 0; i < caps.size(); ++i)
          for (int o = 0; o < world->size(); ++o) {
            const Obstacle& ob = cs.obstacles[static_cast<std::size_t>(o)];
            exact[i] = std::min(exact[i], world->distance(caps[i], o).distance);
            brute[i] = std::min(brute[i], ob.type == ShapeType::Mesh
                                              ? reference::capsuleMeshDistance(caps[i], ob)
                                              : reference::pointSegmentDistance(ob.pose.translation(), caps[i].a,
                                                                                caps[i].b) - ob.radius - caps[i].radius);
          }
        for (std::size_t i = 0; i < caps.size(); ++i) CHECK(exact[i] == Approx(brute[i]).margin(1e-9));
        for (int i = 0; i < checker->numCapsules(); ++i)
          for (int j = i + 1; j < checker->numCapsules(); ++j)
            if (checker->selfPairChecked(i, j)) {
              const double x = CollisionChecker::capsuleDistance(caps[static_cast<std::size_t>(i)],
                                                                 caps[static_cast<std::size_t>(j)]).distance;
              exact[static_cast<std::size_t>(i)] = std::min(exact[static_cast<std::size_t>(i)], x);
              exact[static_cast<std::size_t>(j)] = std::min(exact[static_cast<std::size_t>(j)], x);
            }
        const double min_exact = *std::min_element(exact.begin(), exact.end());
        CHECK(checker->clearance(q, s) == min_exact);
        CHECK(checker->closestPair(q, s).distance == min_exact);
        CHECK(checker->inCollision(q, s) == (min_exact <= 0.0));
        for (const double cutoff : {opt.safety_margin, kInfinity}) {
          checker->capsuleClearances(q, s, cutoff, d);
          for (std::size_t i = 0; i < caps.size(); ++i) CHECK(d[i] == (exact[i] < cutoff ? exact[i] : kInfinity));
        }
        for (const double margin : {0.0, opt.safety_margin, 20.0})
          CHECK(checker->withinMargin(q, s, margin) == (min_exact < margin));
        ts->residuals(q, V::Zero(), res);
        for (std::size_t i = 0; i < caps.size(); ++i)
          CHECK(res[static_cast<Eigen::Index>(i)] ==
                Approx(std::sqrt(opt.penalty_weight) * std::max(0.0, opt.safety_margin - exact[i])).margin(1e-9));
        // The base is the first capsule's end: on the plate's corner its axis touches it.
        if (base_plate) CHECK(checker->clearance(q, s) <= -caps[0].radius);
        if (base_plate && t == 0) CHECK(min_exact == -caps[0].radius);
      }
    }
  }
}

TEST_CASE("the library calls no FCL distance or collision query", "[collision][mesh]") {
  // libccd's GJK aborts the host on touching inputs (docs/collision.md): FCL may build the mesh
  // BVH, but no distance or collision function of FCL may be reachable from the library.
  namespace fs = std::filesystem;
  int files = 0;
  for (const fs::path dir : {fs::path(ARCIK_SOURCE_DIR) / "lib/src", fs::path(ARCIK_SOURCE_DIR) / "lib/include"})
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      std::ifstream f(e.path());
      const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      INFO(e.path().string());
      for (const char* call : {"fcl::distance", "fcl::collide", "narrowphase/", "broadphase/", "GJKSolver", "distanceFcl"})
        CHECK(text.find(call) == std::string::npos);
      ++files;
    }
  CHECK(files > 20);
  // The case that aborted through the former CollisionWorld::distanceFcl: parallel capsules
  // touching along their length, and a capsule touching a sphere end-on; exact closed forms.
  const CollisionWorld w({Obstacle::capsule(at(V(4, 0, 5)), 2.0, 10.0), Obstacle::sphere(V(0, 0, 15), 3.0)});
  const Capsule c = makeCapsule(V(0, 0, 0), V(0, 0, 10), 2.0);
  CHECK(w.distance(c, 0).distance == 0.0);
  CHECK(w.distance(c, 1).distance == 0.0);
  CHECK(w.intersects(c, 0));
}
