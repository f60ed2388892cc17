#pragma once
// Shared helpers of the collision tests: shapes, random worlds and configurations.

#include <memory>
#include <vector>

#include "arcik/collision/obstacle.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/kinematics/capsule_chain.hpp"
#include "arcik/model/robot.hpp"

namespace arcik::testing {

// An axis-aligned cube mesh of edge `edge` centred at the origin, outward-facing triangles.
inline std::shared_ptr<TriangleMesh> cubeMesh(const Eigen::Vector3d& size) {
  auto m = std::make_shared<TriangleMesh>();
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    m->vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m->triangles.emplace_back(t[0], t[1], t[2]);
  return m;
}

inline Eigen::VectorXd randomConfig(const Robot& robot, Rng& rng, double scale = 1.0) {
  Eigen::VectorXd q(robot.numVariables());
  for (int i = 0; i < q.size(); ++i) q[i] = scale * rng.uniform(robot.lowerBounds()[i], robot.upperBounds()[i]);
  return q;
}

inline Capsule makeCapsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  Capsule c;
  c.a = a;
  c.b = b;
  c.radius = r;
  return c;
}

inline Eigen::Isometry3d at(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = rotationFromRpy(rpy);
  x.translation() = p;
  return x;
}

inline Eigen::Vector3d randomPoint(Rng& rng, double lo, double hi) {
  return Eigen::Vector3d(rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi));
}

// A random world of spheres, boxes, cylinders and capsules around the robot's workspace.
inline std::vector<Obstacle> randomObstacles(int n, Rng& rng, double lo = -250, double hi = 350) {
  std::vector<Obstacle> obs;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = randomPoint(rng, lo, hi);
    const Eigen::Vector3d rpy = randomPoint(rng, -3, 3);
    switch (rng.index(4)) {
      case 0: obs.push_back(Obstacle::sphere(p, rng.uniform(2, 15))); break;
      case 1: obs.push_back(Obstacle::box(at(p, rpy), randomPoint(rng, 2, 25))); break;
      case 2: obs.push_back(Obstacle::cylinder(at(p, rpy), rng.uniform(2, 10), rng.uniform(2, 30))); break;
      default: obs.push_back(Obstacle::capsule(at(p, rpy), rng.uniform(2, 10), rng.uniform(0, 30))); break;
    }
  }
  return obs;
}

}  // namespace arcik::testing
