#include "arcik/collision/collision_world.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "arcik/errors.hpp"
#include "segment_distance.hpp"

namespace arcik {

struct CollisionWorld::Impl {
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geometry;  // read-only after construction
  std::vector<fcl::Transform3d> pose;
  // Capsule and cylinder axes as world segments (closed-form narrow phase and bounds).
  std::vector<Eigen::Vector3d> p0, p1;
};

namespace {

using Mesh = fcl::BVHModel<fcl::OBBRSSd>;

void axisEnds(const Obstacle& o, Eigen::Vector3d& p0, Eigen::Vector3d& p1) {
  const Eigen::Vector3d half = 0.5 * o.length * o.pose.linear().col(2);
  p0 = o.pose.translation() - half;
  p1 = o.pose.translation() + half;
}

Aabb obstacleBounds(const Obstacle& o) {
  const Eigen::Vector3d c = o.pose.translation();
  const Eigen::Matrix3d r = o.pose.linear();
  switch (o.type) {
    case ShapeType::Sphere:
      return Aabb(c.array() - o.radius, c.array() + o.radius);
    case ShapeType::Box: {
      const Eigen::Vector3d e = r.cwiseAbs() * (0.5 * o.size);
      return Aabb(c - e, c + e);
    }
    case ShapeType::Cylinder: {
      // Per axis: half the length times |axis_i| plus the disc's reach r sqrt(1 - axis_i^2).
      const Eigen::Vector3d z = r.col(2);
      Eigen::Vector3d e;
      for (int i = 0; i < 3; ++i)
        e[i] = 0.5 * o.length * std::abs(z[i]) + o.radius * std::sqrt(std::max(0.0, 1.0 - z[i] * z[i]));
      return Aabb(c - e, c + e);
    }
    case ShapeType::Capsule: {
      Eigen::Vector3d p0, p1;
      axisEnds(o, p0, p1);
      return Aabb(p0.cwiseMin(p1).array() - o.radius, p0.cwiseMax(p1).array() + o.radius);
    }
    case ShapeType::Mesh: {
      Aabb b;
      for (const auto& v : o.mesh->vertices) b.extend(o.pose * v);
      // Flat meshes have zero thickness; keep the box non-degenerate for the tree.
      return Aabb(b.min().array() - 1e-9, b.max().array() + 1e-9);
    }
  }
  return Aabb();
}

std::shared_ptr<fcl::CollisionGeometryd> makeGeometry(const Obstacle& o) {
  switch (o.type) {
    case ShapeType::Sphere: return std::make_shared<fcl::Sphered>(o.radius);
    case ShapeType::Box: return std::make_shared<fcl::Boxd>(o.size);
    case ShapeType::Cylinder: return std::make_shared<fcl::Cylinderd>(o.radius, o.length);
    case ShapeType::Capsule: return std::make_shared<fcl::Capsuled>(o.radius, o.length);
    case ShapeType::Mesh: {
      auto m = std::make_shared<Mesh>();
      std::vector<fcl::Triangle> tris;
      tris.reserve(o.mesh->triangles.size());
      for (const auto& t : o.mesh->triangles)
        tris.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
      if (m->beginModel() != fcl::BVH_OK || m->addSubModel(o.mesh->vertices, tris) != fcl::BVH_OK ||
          m->endModel() != fcl::BVH_OK)
        throw Error("mesh obstacle '" + o.name + "': FCL could not build its BVH");
      m->computeLocalAABB();
      return m;
    }
  }
  return nullptr;
}

// A robot capsule as an FCL shape and pose: FCL capsules are centred with their axis along z.
struct FclCapsule {
  fcl::Capsuled shape;
  fcl::Transform3d tf;
  explicit FclCapsule(const Capsule& c) : shape(c.radius, (c.b - c.a).norm()), tf(fcl::Transform3d::Identity()) {
    const Eigen::Vector3d d = c.b - c.a;
    if (d.squaredNorm() > 0.0) tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
    tf.translation() = 0.5 * (c.a + c.b);
  }
};

[[noreturn]] void rethrowFcl(const std::exception& e, const Obstacle& o) {
  throw Error(std::string("FCL failed against ") + toString(o.type) + " obstacle '" + o.name + "': " + e.what());
}

}  // namespace

CollisionWorld::CollisionWorld(std::vector<Obstacle> obstacles) : obstacles_(std::move(obstacles)) {
  auto impl = std::make_unique<Impl>();
  std::vector<Aabb> boxes;
  boxes.reserve(obstacles_.size());
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    Obstacle& o = obstacles_[i];
    const std::string where = "obstacles[" + std::to_string(i) + "]";
    try {
      o.validate();
    } catch (const ParameterError& e) {
      std::string msg = e.what();
      const std::string prefix = e.field() + ": ";
      if (msg.compare(0, prefix.size(), prefix) == 0) msg.erase(0, prefix.size());
      throw ParameterError(e.field(), where + " (" + msg + ")");
    }
    if (o.name.empty()) o.name = where;
    impl->geometry.push_back(makeGeometry(o));
    impl->pose.push_back(o.pose);
    Eigen::Vector3d p0 = o.pose.translation(), p1 = p0;
    if (o.type == ShapeType::Capsule || o.type == ShapeType::Cylinder) axisEnds(o, p0, p1);
    impl->p0.push_back(p0);
    impl->p1.push_back(p1);
    boxes.push_back(obstacleBounds(o));
  }
  tree_ = AabbTree(boxes);
  impl_ = std::move(impl);
}

CollisionWorld::~CollisionWorld() = default;

PairDistance CollisionWorld::distanceFcl(const Capsule& c, int i) const {
  const auto k = static_cast<std::size_t>(i);
  const Obstacle& o = obstacles_[k];
  const FclCapsule cap(c);
  // libccd's GJK aborts (a failed assertion in Debian's libfcl) on a zero-length capsule
  // touching a sphere: give FCL a sphere then.
  const fcl::Sphered ball(c.radius);
  const bool point = (c.b - c.a).squaredNorm() == 0.0;
  const fcl::CollisionGeometryd* robot = point ? static_cast<const fcl::CollisionGeometryd*>(&ball) : &cap.shape;
  PairDistance out;
  try {
    if (o.type != ShapeType::Mesh) {
      fcl::DistanceRequestd request(true, true);  // nearest points, signed distance (GJK / EPA)
      fcl::DistanceResultd result;
      fcl::distance(robot, cap.tf, impl_->geometry[k].get(), impl_->pose[k], request, result);
      out.distance = result.min_distance;
      out.on_robot = result.nearest_points[0];
      out.on_other = result.nearest_points[1];
      return out;
    }
    // Meshes: the distance from the capsule's axis (a capsule of radius 0) to the triangles,
    // minus the radius. Exact when separated; when penetrating, the depth R - d_axis across the
    // surface, continuous and growing until the axis reaches the surface (then -R). FCL's own
    // options are worse: its BVH distance is unsigned (0, -1 or garbage when penetrating,
    // depending on the shape) and its contacts' MPR depths are not monotone (docs/collision.md).
    // FCL 0.7 reports mesh-shape nearest points partly in the mesh's frame (oriented BVs):
    // query in the mesh's frame, where that frame is the world, and map back. BVH-shape pairs
    // take the BVH first.
    const fcl::Capsuled axis(0.0, std::max((c.b - c.a).norm(), 1e-9));  // never a bare point (see above)
    const fcl::Transform3d local = impl_->pose[k].inverse() * cap.tf;
    fcl::DistanceRequestd request(true, false);
    fcl::DistanceResultd result;
    fcl::distance(impl_->geometry[k].get(), fcl::Transform3d::Identity(), &axis, local, request, result);
    const double d_axis = std::max(result.min_distance, 0.0);  // < 0: the axis crosses a triangle
    out.distance = d_axis - c.radius;
    out.on_other = impl_->pose[k] * result.nearest_points[0];
    // The shape-side point is not in a documented frame either: take the capsule's surface
    // point nearest to the mesh point (exact when that is the mesh's nearest point).
    const Eigen::Vector3d s = detail::closestOnSegment(out.on_other, c.a, c.b);
    const Eigen::Vector3d v = out.on_other - s;
    const double n = v.norm();
    out.on_robot = s + c.radius * (n > 0.0 ? Eigen::Vector3d(v / n) : detail::anyPerpendicular(c.b - c.a));
  } catch (const std::exception& e) {
    rethrowFcl(e, o);
  }
  return out;
}

namespace {

// Capsule vs a convex primitive through its closed-form signed distance function, in the
// obstacle's frame: min over the capsule's axis of sd, minus the capsule radius (exact when
// separated; when penetrating, the depth of the deepest axis point, a lower bound of the
// translation depth).
template <class Surface>
PairDistance sweptDistance(const Capsule& c, const Eigen::Isometry3d& pose, Surface&& surface) {
  const Eigen::Isometry3d inv = pose.inverse();
  const Eigen::Vector3d a = inv * c.a, b = inv * c.b;
  const double t = detail::minimiseAlongSegment(a, b, [&](const Eigen::Vector3d& p) { return surface(p).sd; });
  const Eigen::Vector3d p = a + t * (b - a);
  const detail::SurfacePoint s = surface(p);
  PairDistance out;
  out.distance = s.sd - c.radius;
  out.on_robot = pose * Eigen::Vector3d(p - c.radius * s.n);
  out.on_other = pose * s.q;
  return out;
}

}  // namespace

PairDistance CollisionWorld::distance(const Capsule& c, int i) const {
  const auto k = static_cast<std::size_t>(i);
  const Obstacle& o = obstacles_[k];
  switch (o.type) {
    case ShapeType::Sphere:
    case ShapeType::Capsule: {
      // Both are swept spheres (a sphere is a capsule of length 0).
      Eigen::Vector3d on_capsule, on_obstacle;
      detail::closestSegmentSegment(c.a, c.b, impl_->p0[k], impl_->p1[k], on_capsule, on_obstacle);
      PairDistance out;
      out.distance = detail::sweptSphereDistance(on_capsule, c.radius, on_obstacle, o.radius,
                                                 detail::anyPerpendicular(c.b - c.a), &out.on_robot, &out.on_other);
      return out;
    }
    case ShapeType::Box: {
      const Eigen::Vector3d h = 0.5 * o.size;
      return sweptDistance(c, o.pose, [&](const Eigen::Vector3d& p) { return detail::boxSurface(p, h); });
    }
    case ShapeType::Cylinder: {
      const double r = o.radius, hl = 0.5 * o.length;
      return sweptDistance(c, o.pose, [&](const Eigen::Vector3d& p) { return detail::cylinderSurface(p, r, hl); });
    }
    case ShapeType::Mesh:
      break;
  }
  return distanceFcl(c, i);
}

double CollisionWorld::signedDistance(const Capsule& c, int i) const {
  const auto k = static_cast<std::size_t>(i);
  const Obstacle& o = obstacles_[k];
  if (o.type == ShapeType::Sphere || o.type == ShapeType::Capsule) {
    // The same operations as distance() and sweptSphereDistance(), minus the points.
    Eigen::Vector3d on_capsule, on_obstacle;
    detail::closestSegmentSegment(c.a, c.b, impl_->p0[k], impl_->p1[k], on_capsule, on_obstacle);
    return (on_obstacle - on_capsule).norm() - c.radius - o.radius;
  }
  return distance(c, i).distance;
}

bool CollisionWorld::intersects(const Capsule& c, int i) const {
  const auto k = static_cast<std::size_t>(i);
  const Obstacle& o = obstacles_[k];
  if (o.type == ShapeType::Sphere || o.type == ShapeType::Capsule) {
    Eigen::Vector3d s, t;
    detail::closestSegmentSegment(c.a, c.b, impl_->p0[k], impl_->p1[k], s, t);
    const double r = c.radius + o.radius;
    return (s - t).squaredNorm() <= r * r;
  }
  // Boxes, cylinders, meshes: the same signed distance as the clearance queries, so the
  // boolean and the clearance never disagree.
  return distance(c, i).distance <= 0.0;
}

bool CollisionWorld::inCollision(const Capsule& c) const {
  return !tree_.visitOverlaps(capsuleBounds(c), [&](int i) { return !intersects(c, i); });
}

PairDistance CollisionWorld::nearest(const Capsule& c, double cutoff, int* obstacle) const {
  PairDistance best;
  int best_i = -1;
  tree_.visitNear(capsuleBounds(c), cutoff, [&](int i) {
    const PairDistance d = distance(c, i);
    if (d.distance < best.distance && d.distance < cutoff) {
      best = d;
      best_i = i;
    }
    return std::min(best.distance, cutoff);
  });
  if (obstacle) *obstacle = best_i;
  return best;
}

// ---------------------------------------------------------------------------------------------

CollisionChecker::CollisionChecker(Robot robot, std::shared_ptr<const CollisionWorld> world, CollisionOptions options)
    : robot_(std::move(robot)), world_(std::move(world)), options_(options) {
  if (!world_) throw ParameterError("world", "must not be null (use an empty CollisionWorld for none)");
  options_.validate();
  const int n = options_.capsules_per_section;
  num_capsules_ = arcik::numCapsules(robot_, n);
  if (!options_.self_collision) return;
  // Arc-length interval of every capsule and its section's tube radius.
  std::vector<double> s0, s1, r;
  double s = 0.0;
  for (const Section& sec : robot_.sections())
    for (int j = 0; j < n; ++j) {
      s0.push_back(s + sec.length * j / n);
      s1.push_back(s + sec.length * (j + 1) / n);
      r.push_back(sec.radius);
      if (j + 1 == n) s += sec.length;
    }
  for (int i = 0; i < num_capsules_; ++i)
    for (int j = i + 2; j < num_capsules_; ++j) {
      const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
      // Rule of the header: the gap along the backbone must be at least 2 (r_i + r_j).
      if (s0[b] - s1[a] >= 2.0 * (r[a] + r[b]) - 1e-9) self_pairs_.emplace_back(i, j);
    }
}

CollisionChecker::Scratch CollisionChecker::makeScratch() const {
  Scratch s;
  s.capsules.reserve(static_cast<std::size_t>(num_capsules_));
  s.spheres.reserve(static_cast<std::size_t>(num_capsules_));
  s.candidates.reserve(static_cast<std::size_t>(world_->size()));
  return s;
}

void CollisionChecker::updateChain(const Eigen::VectorXd& q, Scratch& scratch) const {
  // A NaN pose would be "collision-free" (every comparison with NaN is false): refuse it.
  if (!q.allFinite()) robot_.checkConfiguration(q, "configuration");
  capsuleChain(robot_, q, options_.capsules_per_section, scratch.capsules);
  scratch.spheres.resize(scratch.capsules.size());
  for (std::size_t i = 0; i < scratch.capsules.size(); ++i) {
    const Capsule& c = scratch.capsules[i];
    scratch.spheres[i] << 0.5 * (c.a + c.b), 0.5 * (c.b - c.a).norm() + c.radius;
  }
}

PairDistance CollisionChecker::capsuleDistance(const Capsule& a, const Capsule& b) {
  Eigen::Vector3d s, t;
  detail::closestSegmentSegment(a.a, a.b, b.a, b.b, s, t);
  PairDistance out;
  out.distance = detail::sweptSphereDistance(s, a.radius, t, b.radius, detail::anyPerpendicular(a.b - a.a),
                                             &out.on_robot, &out.on_other);
  return out;
}

namespace {

// Whether two capsules' bounding spheres are at least `gap` apart (then the capsules' signed
// distance is >= gap too: it cannot be below the spheres'). No square root.
inline bool spheresApart(const Eigen::Vector4d& a, const Eigen::Vector4d& b, double gap) {
  const double reach = a[3] + b[3] + gap;
  return reach <= 0.0 || (a.head<3>() - b.head<3>()).squaredNorm() >= reach * reach;
}

}  // namespace

bool CollisionChecker::inCollision(const Eigen::VectorXd& q, Scratch& scratch) const {
  updateChain(q, scratch);
  const auto& caps = scratch.capsules;
  const auto& sph = scratch.spheres;
  if (!world_->empty())
    for (const Capsule& c : caps)
      if (world_->inCollision(c)) return true;
  for (const auto& [i, j] : self_pairs_) {
    if (spheresApart(sph[static_cast<std::size_t>(i)], sph[static_cast<std::size_t>(j)], 1e-12)) continue;
    const Capsule& a = caps[static_cast<std::size_t>(i)];
    const Capsule& b = caps[static_cast<std::size_t>(j)];
    Eigen::Vector3d s, t;
    detail::closestSegmentSegment(a.a, a.b, b.a, b.b, s, t);
    const double r = a.radius + b.radius;
    if ((s - t).squaredNorm() <= r * r) return true;
  }
  return false;
}

ClosestPair CollisionChecker::closestPair(const Eigen::VectorXd& q, Scratch& scratch) const {
  updateChain(q, scratch);
  const auto& caps = scratch.capsules;
  const auto& sph = scratch.spheres;
  ClosestPair best;
  if (!world_->empty()) {
    const AabbTree& tree = world_->broadPhase();
    for (int ci = 0; ci < num_capsules_; ++ci) {
      const Capsule& c = caps[static_cast<std::size_t>(ci)];
      // One bound shared by all capsules: later capsules only look where they could win.
      tree.visitNear(capsuleBounds(c), best.distance, [&](int i) {
        const PairDistance d = world_->distance(c, i);
        if (d.distance < best.distance) {
          best.distance = d.distance;
          best.capsule = ci;
          best.obstacle = i;
          best.other_capsule = -1;
          best.on_robot = d.on_robot;
          best.on_other = d.on_other;
        }
        return best.distance;
      });
    }
  }
  for (const auto& [i, j] : self_pairs_) {
    if (best.distance < kInfinity &&
        spheresApart(sph[static_cast<std::size_t>(i)], sph[static_cast<std::size_t>(j)], best.distance))
      continue;
    const PairDistance d = capsuleDistance(caps[static_cast<std::size_t>(i)], caps[static_cast<std::size_t>(j)]);
    if (d.distance < best.distance) {
      best.distance = d.distance;
      best.capsule = i;
      best.obstacle = -1;
      best.other_capsule = j;
      best.on_robot = d.on_robot;
      best.on_other = d.on_other;
    }
  }
  return best;
}

// Per capsule, the smallest signed distance to any obstacle when below the (finite) cutoff, as
// CollisionWorld::nearest gives it, with one broad-phase query per section instead of one per
// capsule: the obstacles whose boxes come within the cutoff of the section's capsules' box
// (per axis: a superset of those within the cutoff of any of its capsules), then per capsule
// the exact distance of each candidate whose box is not already farther than the best so far.
// Same minimum as nearest (the order of visits cannot change a minimum).
void CollisionChecker::obstacleClearances(const std::vector<Capsule>& caps, double cutoff, std::vector<int>& candidates,
                                          std::vector<double>& out) const {
  const AabbTree& tree = world_->broadPhase();
  const int per = options_.capsules_per_section, n = static_cast<int>(caps.size());
  const double grow = std::max(cutoff, 0.0);
  for (int first = 0; first < n; first += per) {
    const int last = std::min(n, first + per);
    Aabb group;
    for (int ci = first; ci < last; ++ci) group.extend(capsuleBounds(caps[static_cast<std::size_t>(ci)]));
    const Aabb query(group.min().array() - grow, group.max().array() + grow);
    candidates.clear();
    tree.visitOverlaps(query, [&](int i) {
      candidates.push_back(i);
      return true;
    });
    if (candidates.empty()) continue;
    for (int ci = first; ci < last; ++ci) {
      const Capsule& c = caps[static_cast<std::size_t>(ci)];
      const Aabb box = capsuleBounds(c);
      double best = cutoff;  // only distances below the cutoff count
      bool found = false;
      for (const int i : candidates) {
        const Aabb& b = world_->bounds(i);
        // The boxes' squared gap: a lower bound of the distance (as in AabbTree::visitNear).
        const double gap2 = (box.min() - b.max()).cwiseMax(b.min() - box.max()).cwiseMax(0.0).squaredNorm();
        if (gap2 > 0.0 && (best <= 0.0 || gap2 >= best * best)) continue;
        const double d = world_->signedDistance(c, i);
        if (d < best) {
          best = d;
          found = true;
        }
      }
      if (found) out[static_cast<std::size_t>(ci)] = best;
    }
  }
}

void CollisionChecker::capsuleClearances(const Eigen::VectorXd& q, Scratch& scratch, double cutoff,
                                         std::vector<double>& out) const {
  updateChain(q, scratch);
  const auto& caps = scratch.capsules;
  const auto& sph = scratch.spheres;
  out.assign(static_cast<std::size_t>(num_capsules_), kInfinity);
  if (!world_->empty()) {
    if (std::isfinite(cutoff))
      obstacleClearances(caps, cutoff, scratch.candidates, out);
    else
      for (std::size_t ci = 0; ci < caps.size(); ++ci) out[ci] = world_->nearest(caps[ci], cutoff).distance;
  }
  for (const auto& [i, j] : self_pairs_) {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
    // Skip unless the pair could come below the cutoff and improve one of its two entries.
    if (spheresApart(sph[a], sph[b], std::min(cutoff, std::max(out[a], out[b])))) continue;
    const double d = capsuleDistance(caps[a], caps[b]).distance;
    if (d < cutoff) {
      out[a] = std::min(out[a], d);
      out[b] = std::min(out[b], d);
    }
  }
}

}  // namespace arcik
