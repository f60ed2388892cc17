#include "arcik/collision/collision_world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "arcik/errors.hpp"
#include "mesh_bvh.hpp"
#include "segment_distance.hpp"

namespace arcik {

using MeshGeometry = detail::MeshBvh;

struct CollisionWorld::Impl {
  std::vector<std::unique_ptr<const MeshGeometry>> mesh;  // null for primitives; read-only
  std::vector<Eigen::Isometry3d> inverse_pose;
  // Capsule and cylinder axes as world segments (narrow phase and bounds).
  std::vector<Eigen::Vector3d> p0, p1;
};

namespace {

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
      throw ParameterError(e.field(), where + " (" + e.message() + ")");
    }
    if (o.name.empty()) o.name = where;
    impl->mesh.push_back(o.type == ShapeType::Mesh ? std::make_unique<const MeshGeometry>(o.mesh) : nullptr);
    impl->inverse_pose.push_back(o.pose.inverse());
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

namespace {

// Capsule vs mesh: the distance from the capsule's axis (a segment) to the triangles minus the
// radius, computed in the mesh's frame. Exact when separated; when penetrating, R - (axis
// distance) across the surface, continuous, reaching -R once the axis touches or crosses a
// triangle (docs/collision.md). Exact when below `bound`, else kInfinity; `stop` as in
// MeshBvh::axisDistance2.
PairDistance meshDistance(const MeshGeometry& m, const Eigen::Isometry3d& pose, const Eigen::Isometry3d& inverse,
                          const Capsule& c, double bound, double stop, Eigen::Vector3d* axis_point = nullptr) {
  PairDistance out;
  // The axis distance is >= 0: nothing is below a bound <= -R. Otherwise search the axis
  // distances below bound + R, widened by a relative 1e-9 so that rounding never loses one.
  if (!(bound > -c.radius)) return out;
  const double axis_bound = (bound + c.radius) * (1.0 + 1e-9) + 1e-300;
  Eigen::Vector3d on_axis = Eigen::Vector3d::Zero(), on_mesh = Eigen::Vector3d::Zero();
  // At least the smallest double, so that an axis touching the mesh (0) is found for any bound.
  const double limit2 = std::max(axis_bound * axis_bound, std::numeric_limits<double>::denorm_min());
  const double d2 = m.axisDistance2(inverse * c.a, inverse * c.b, limit2, stop, on_axis, on_mesh);
  if (d2 == kInfinity) return out;
  out.distance = std::sqrt(d2) - c.radius;
  if (!(out.distance < bound)) {
    out.distance = kInfinity;
    return out;
  }
  out.on_other = pose * on_mesh;
  const Eigen::Vector3d s = pose * on_axis;
  if (axis_point) *axis_point = s;
  const Eigen::Vector3d v = out.on_other - s;
  const double n = v.norm();
  out.on_robot = s + c.radius * (n > 0.0 ? Eigen::Vector3d(v / n) : detail::anyPerpendicular(c.b - c.a));
  return out;
}

}  // namespace

namespace {

// Capsule vs a convex primitive through its signed distance function (closed form), in the
// obstacle's frame: min over the capsule's axis of sd by golden section
// (detail::minimiseAlongSegment), minus the capsule radius (exact when
// separated; when penetrating, the depth of the deepest axis point, a lower bound of the
// translation depth).
// With `contact`, also the axis parameter and the world-frame outward normal (the signed
// distance function's gradient at the axis point).
template <class Surface>
PairDistance sweptDistance(const Capsule& c, const Eigen::Isometry3d& pose, const Eigen::Isometry3d& inv,
                           Surface&& surface, CapsuleContact* contact = nullptr) {
  const Eigen::Vector3d a = inv * c.a, b = inv * c.b;
  const double t = detail::minimiseAlongSegment(a, b, [&](const Eigen::Vector3d& p) { return surface(p).sd; });
  const Eigen::Vector3d p = a + t * (b - a);
  const detail::SurfacePoint s = surface(p);
  PairDistance out;
  out.distance = s.sd - c.radius;
  out.on_robot = pose * Eigen::Vector3d(p - c.radius * s.n);
  out.on_other = pose * s.q;
  if (contact) {
    contact->s = t;
    contact->normal = pose.linear() * s.n;
    contact->gradient = s.sd > 0.0;  // outside, the distance to a convex solid is smooth
  }
  return out;
}

// The parameter of point p of segment [a, b] (0 for a segment of zero length).
double segmentParameter(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double l2 = d.squaredNorm();
  return l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
}

// The unit vector from `from` to `to`, or 0 when they coincide.
Eigen::Vector3d unitOrZero(const Eigen::Vector3d& to, const Eigen::Vector3d& from) {
  const Eigen::Vector3d d = to - from;
  const double n = d.norm();
  return n > 0.0 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::Zero();
}

}  // namespace

PairDistance CollisionWorld::distance(const Capsule& c, int i, double bound) const {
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
      return sweptDistance(c, o.pose, impl_->inverse_pose[k],
                           [&](const Eigen::Vector3d& p) { return detail::boxSurface(p, h); });
    }
    case ShapeType::Cylinder: {
      const double r = o.radius, hl = 0.5 * o.length;
      return sweptDistance(c, o.pose, impl_->inverse_pose[k],
                           [&](const Eigen::Vector3d& p) { return detail::cylinderSurface(p, r, hl); });
    }
    case ShapeType::Mesh:
      break;
  }
  return meshDistance(*impl_->mesh[k], o.pose, impl_->inverse_pose[k], c, bound, 0.0);
}

double CollisionWorld::signedDistance(const Capsule& c, int i, double bound) const {
  const auto k = static_cast<std::size_t>(i);
  const Obstacle& o = obstacles_[k];
  if (o.type == ShapeType::Sphere || o.type == ShapeType::Capsule) {
    // The same operations as distance() and sweptSphereDistance(), minus the points.
    Eigen::Vector3d on_capsule, on_obstacle;
    detail::closestSegmentSegment(c.a, c.b, impl_->p0[k], impl_->p1[k], on_capsule, on_obstacle);
    return (on_obstacle - on_capsule).norm() - c.radius - o.radius;
  }
  return distance(c, i, bound).distance;
}

CapsuleContact CollisionWorld::contact(const Capsule& c, int i) const {
  const auto k = static_cast<std::size_t>(i);
  const Obstacle& o = obstacles_[k];
  CapsuleContact out;
  out.obstacle = i;
  switch (o.type) {
    case ShapeType::Sphere:
    case ShapeType::Capsule: {
      // The distance() of swept spheres: |p - p'| - R - r' with p, p' the cores' closest points.
      Eigen::Vector3d on_capsule, on_obstacle;
      detail::closestSegmentSegment(c.a, c.b, impl_->p0[k], impl_->p1[k], on_capsule, on_obstacle);
      out.distance = (on_obstacle - on_capsule).norm() - c.radius - o.radius;
      out.s = segmentParameter(on_capsule, c.a, c.b);
      out.normal = unitOrZero(on_capsule, on_obstacle);
      return out;
    }
    case ShapeType::Box: {
      const Eigen::Vector3d h = 0.5 * o.size;
      out.distance = sweptDistance(c, o.pose, impl_->inverse_pose[k],
                                   [&](const Eigen::Vector3d& p) { return detail::boxSurface(p, h); }, &out)
                         .distance;
      return out;
    }
    case ShapeType::Cylinder: {
      const double r = o.radius, hl = 0.5 * o.length;
      out.distance = sweptDistance(c, o.pose, impl_->inverse_pose[k],
                                   [&](const Eigen::Vector3d& p) { return detail::cylinderSurface(p, r, hl); }, &out)
                         .distance;
      return out;
    }
    case ShapeType::Mesh:
      break;
  }
  // A mesh: the axis distance minus the radius, so its gradient is the unit vector from the
  // nearest mesh point to the nearest axis point.
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();
  const PairDistance d = meshDistance(*impl_->mesh[k], o.pose, impl_->inverse_pose[k], c, kInfinity, 0.0, &axis_point);
  out.distance = d.distance;
  if (d.distance < kInfinity) {
    out.s = segmentParameter(axis_point, c.a, c.b);
    out.normal = unitOrZero(axis_point, d.on_other);
    out.gradient = d.distance + c.radius > 1e-9 * std::max(1.0, c.radius);  // not an axis crossing the mesh
  }
  return out;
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
  // boolean and the clearance never disagree (a mesh search may stop at the first triangle
  // within the radius: the full minimum is then within it too).
  if (o.type == ShapeType::Mesh)
    return meshDistance(*impl_->mesh[k], o.pose, impl_->inverse_pose[k], c, std::nextafter(0.0, 1.0), c.radius)
               .distance <= 0.0;
  return distance(c, i).distance <= 0.0;
}

bool CollisionWorld::inCollision(const Capsule& c) const {
  return !tree_.visitOverlaps(capsuleBounds(c), [&](int i) { return !intersects(c, i); });
}

PairDistance CollisionWorld::nearest(const Capsule& c, double cutoff, int* obstacle) const {
  PairDistance best;
  int best_i = -1;
  tree_.visitNear(capsuleBounds(c), cutoff, [&](int i) {
    const PairDistance d = distance(c, i, std::min(best.distance, cutoff));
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
    : CollisionChecker(std::make_shared<const Robot>(std::move(robot)), std::move(world), options) {}

CollisionChecker::CollisionChecker(std::shared_ptr<const Robot> robot, std::shared_ptr<const CollisionWorld> world,
                                   CollisionOptions options)
    : robot_(std::move(robot)), world_(std::move(world)), options_(options) {
  if (!robot_) throw ParameterError("robot", "must not be null");
  if (!world_) throw ParameterError("world", "must not be null (use an empty CollisionWorld for none)");
  options_.validate();
  const int n = options_.capsules_per_section;
  const std::int64_t total = static_cast<std::int64_t>(robot_->numSections()) * n;
  require(total <= kMaxCapsules, "CollisionOptions::capsules_per_section",
          "gives " + std::to_string(total) + " capsules for " + std::to_string(robot_->numSections()) +
              " sections; at most kMaxCapsules = " + std::to_string(kMaxCapsules) +
              " (sections x capsules_per_section) are supported");
  num_capsules_ = arcik::numCapsules(*robot_, n);
  if (!options_.self_collision) return;
  // Arc-length interval of every capsule and its section's tube radius, folded into the rule's
  // two numbers per capsule.
  pair_key_.reserve(static_cast<std::size_t>(num_capsules_));
  pair_threshold_.reserve(static_cast<std::size_t>(num_capsules_));
  // An extensible section counts at its shortest: the pairs skipped are those that may touch
  // along the backbone at some length.
  double s = 0.0;
  for (const Section& sec : robot_->sections()) {
    const double len = sec.shortest();
    for (int j = 0; j < n; ++j) {
      const double s0 = s + len * j / n, s1 = s + len * (j + 1) / n;
      pair_key_.push_back(s0 - 2.0 * sec.radius);
      pair_threshold_.push_back(s1 + 2.0 * sec.radius - 1e-9);
      if (j + 1 == n) s += len;
    }
  }
  // numSelfPairs: for i from the end, count the keys of j >= i + 2 that reach i's threshold
  // (a Fenwick tree over the keys' ranks): O(n log n), nothing per pair.
  std::vector<double> sorted = pair_key_;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::int64_t> fenwick(sorted.size() + 1, 0);
  std::int64_t inserted = 0;
  for (int i = num_capsules_ - 3; i >= 0; --i) {
    const double key = pair_key_[static_cast<std::size_t>(i + 2)];
    for (auto r = static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), key) - sorted.begin()) + 1;
         r < fenwick.size(); r += r & (~r + 1))
      ++fenwick[r];
    ++inserted;
    // Keys below the threshold: ranks [1, below].
    std::int64_t under = 0;
    for (auto r = static_cast<std::size_t>(
             std::lower_bound(sorted.begin(), sorted.end(), pair_threshold_[static_cast<std::size_t>(i)]) - sorted.begin());
         r > 0; r -= r & (~r + 1))
      under += fenwick[r];
    num_self_pairs_ += inserted - under;
  }
  buildChainTree();
}

bool CollisionChecker::selfPairChecked(int i, int j) const {
  if (!options_.self_collision || i == j || std::min(i, j) < 0 || std::max(i, j) >= num_capsules_) return false;
  return pairChecked(std::min(i, j), std::max(i, j));
}

void CollisionChecker::buildChainTree() {
  constexpr int kLeafSize = 8;
  chain_tree_.clear();
  chain_tree_.reserve(static_cast<std::size_t>(2 * (num_capsules_ / kLeafSize + 1)));
  // Preorder: a node is created before its children, so a reverse sweep sees children first.
  struct Todo {
    int node, depth;
  };
  std::vector<Todo> todo;
  chain_tree_.push_back(ChainNode{0, num_capsules_, -1, -1, -1, 0.0, 0.0});
  todo.push_back({0, 1});
  chain_depth_ = 1;
  while (!todo.empty()) {
    const Todo t = todo.back();
    todo.pop_back();
    chain_depth_ = std::max(chain_depth_, t.depth);
    const ChainNode n = chain_tree_[static_cast<std::size_t>(t.node)];
    if (n.last - n.first <= kLeafSize) continue;
    const int mid = n.first + (n.last - n.first) / 2;
    const int l = static_cast<int>(chain_tree_.size());
    chain_tree_.push_back(ChainNode{n.first, mid, -1, -1, t.node, 0.0, 0.0});
    chain_tree_.push_back(ChainNode{mid, n.last, -1, -1, t.node, 0.0, 0.0});
    chain_tree_[static_cast<std::size_t>(t.node)].left = l;
    chain_tree_[static_cast<std::size_t>(t.node)].right = l + 1;
    todo.push_back({l + 1, t.depth + 1});
    todo.push_back({l, t.depth + 1});
  }
  // visitSelfLeaves' fixed stack holds 3 depth + 1 pairs; kMaxCapsules keeps the depth at 16.
  if (3 * chain_depth_ + 1 > 128)
    throw Error("self-collision tree too deep for " + std::to_string(num_capsules_) + " capsules");
  for (auto it = chain_tree_.rbegin(); it != chain_tree_.rend(); ++it) {
    ChainNode& n = *it;
    n.max_key = -kInfinity;
    n.min_threshold = kInfinity;
    for (int i = n.first; i < n.last; ++i) {
      n.max_key = std::max(n.max_key, pair_key_[static_cast<std::size_t>(i)]);
      n.min_threshold = std::min(n.min_threshold, pair_threshold_[static_cast<std::size_t>(i)]);
    }
  }
}

CollisionChecker::Scratch CollisionChecker::makeScratch() const {
  Scratch s;
  s.capsules.reserve(static_cast<std::size_t>(num_capsules_));
  s.spheres.reserve(static_cast<std::size_t>(num_capsules_));
  s.candidates.reserve(static_cast<std::size_t>(world_->size()));
  s.chain_boxes.reserve(chain_tree_.size());
  s.chain_bounds.reserve(chain_tree_.size());
  return s;
}

void CollisionChecker::updateChain(const Eigen::VectorXd& q, Scratch& scratch) const {
  // A NaN pose would be "collision-free" (every comparison with NaN is false): refuse it.
  if (!q.allFinite()) robot_->checkConfiguration(q, "configuration");
  capsuleChain(*robot_, q, options_.capsules_per_section, scratch.capsules);
  scratch.spheres.resize(scratch.capsules.size());
  for (std::size_t i = 0; i < scratch.capsules.size(); ++i) {
    const Capsule& c = scratch.capsules[i];
    scratch.spheres[i] << 0.5 * (c.a + c.b), 0.5 * (c.b - c.a).norm() + c.radius;
  }
  if (!chain_tree_.empty()) updateChainBoxes(scratch);
}

void CollisionChecker::updateChainBoxes(Scratch& scratch) const {
  scratch.chain_boxes.resize(chain_tree_.size());
  for (std::size_t k = chain_tree_.size(); k-- > 0;) {
    const ChainNode& n = chain_tree_[k];
    Aabb& box = scratch.chain_boxes[k];
    if (n.left >= 0) {
      box = scratch.chain_boxes[static_cast<std::size_t>(n.left)];
      box.extend(scratch.chain_boxes[static_cast<std::size_t>(n.right)]);
    } else {
      box.setEmpty();
      for (int i = n.first; i < n.last; ++i) box.extend(capsuleBounds(scratch.capsules[static_cast<std::size_t>(i)]));
    }
  }
}

template <class Prune, class Leaf>
bool CollisionChecker::visitSelfLeaves(const Scratch& /*scratch*/, Prune&& prune, Leaf&& leaf) const {
  if (chain_tree_.empty()) return true;
  // Each step replaces one pair by at most four one level down: 3 depth + 1 entries suffice
  // (depth <= 17 for kMaxCapsules capsules in leaves of 8).
  std::array<std::pair<int, int>, 128> stack;
  int top = 0;
  stack[static_cast<std::size_t>(top++)] = {0, 0};
  auto push = [&](int a, int b) { stack[static_cast<std::size_t>(top++)] = {a, b}; };
  while (top > 0) {
    const auto [ia, ib] = stack[static_cast<std::size_t>(--top)];
    const ChainNode& a = chain_tree_[static_cast<std::size_t>(ia)];
    const ChainNode& b = chain_tree_[static_cast<std::size_t>(ib)];
    // No checked pair can lie below: every key of b is short of every threshold of a, or no
    // j > i + 1 exists.
    if (b.max_key < a.min_threshold) continue;
    if (ia == ib ? a.last - a.first < 3 : b.last - 1 < a.first + 2) continue;
    if (ia != ib && prune(ia, ib)) continue;
    const bool a_leaf = a.left < 0, b_leaf = b.left < 0;
    if (a_leaf && b_leaf) {
      if (!leaf(a, b)) return false;
    } else if (ia == ib) {
      push(a.right, a.right);
      push(a.left, a.right);
      push(a.left, a.left);
    } else if (a_leaf) {
      push(ia, b.right);
      push(ia, b.left);
    } else if (b_leaf) {
      push(a.right, ib);
      push(a.left, ib);
    } else {
      push(a.right, b.right);
      push(a.right, b.left);
      push(a.left, b.right);
      push(a.left, b.left);
    }
  }
  return true;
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

// Whether the gap between two boxes alone shows that whatever they hold is at least `bound`
// apart: a positive gap of at least the bound (any positive gap when bound <= 0). The gap is a
// lower bound of the distance (as in AabbTree::visitNear), compared squared.
inline bool gapAtLeast(const Aabb& a, const Aabb& b, double bound) {
  const double gap2 = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0).squaredNorm();
  return gap2 > 0.0 && (bound <= 0.0 || gap2 >= bound * bound);
}

// Whether two boxes are more than 0 and at least `gap` apart (then so are the capsules in them).
inline bool boxesApart(const Aabb& a, const Aabb& b, double gap) {
  const double d = aabbDistance(a, b);
  return d > 0.0 && d >= gap;
}

}  // namespace

// Calls f(i, j) for every checked pair i < j with i in leaf a and j in leaf b (a == b, or a's
// capsules before b's), until f returns false.
template <class F>
static bool forCheckedPairs(int a_first, int a_last, int b_first, int b_last, bool same, F&& f) {
  for (int i = a_first; i < a_last; ++i)
    for (int j = same ? i + 2 : std::max(b_first, i + 2); j < b_last; ++j)
      if (!f(i, j)) return false;
  return true;
}

bool CollisionChecker::inCollision(const Eigen::VectorXd& q, Scratch& scratch) const {
  updateChain(q, scratch);
  const auto& caps = scratch.capsules;
  const auto& sph = scratch.spheres;
  const auto& boxes = scratch.chain_boxes;
  if (!world_->empty())
    for (const Capsule& c : caps)
      if (world_->inCollision(c)) return true;
  return !visitSelfLeaves(
      scratch,
      [&](int a, int b) {
        return !aabbOverlap(boxes[static_cast<std::size_t>(a)], boxes[static_cast<std::size_t>(b)]);
      },
      [&](const ChainNode& a, const ChainNode& b) {
        return forCheckedPairs(a.first, a.last, b.first, b.last, &a == &b, [&](int i, int j) {
          if (!pairChecked(i, j)) return true;
          if (spheresApart(sph[static_cast<std::size_t>(i)], sph[static_cast<std::size_t>(j)], 1e-12)) return true;
          const Capsule& ca = caps[static_cast<std::size_t>(i)];
          const Capsule& cb = caps[static_cast<std::size_t>(j)];
          Eigen::Vector3d s, t;
          detail::closestSegmentSegment(ca.a, ca.b, cb.a, cb.b, s, t);
          const double r = ca.radius + cb.radius;
          return (s - t).squaredNorm() > r * r;
        });
      });
}

ClosestPair CollisionChecker::closestPair(const Eigen::VectorXd& q, Scratch& scratch) const {
  updateChain(q, scratch);
  const auto& caps = scratch.capsules;
  const auto& sph = scratch.spheres;
  const auto& boxes = scratch.chain_boxes;
  ClosestPair best;
  if (!world_->empty()) {
    const AabbTree& tree = world_->broadPhase();
    for (int ci = 0; ci < num_capsules_; ++ci) {
      const Capsule& c = caps[static_cast<std::size_t>(ci)];
      // One bound shared by all capsules: later capsules only look where they could win.
      tree.visitNear(capsuleBounds(c), best.distance, [&](int i) {
        const PairDistance d = world_->distance(c, i, best.distance);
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
  visitSelfLeaves(
      scratch,
      [&](int a, int b) {
        return boxesApart(boxes[static_cast<std::size_t>(a)], boxes[static_cast<std::size_t>(b)], best.distance);
      },
      [&](const ChainNode& a, const ChainNode& b) {
        return forCheckedPairs(a.first, a.last, b.first, b.last, &a == &b, [&](int i, int j) {
          if (!pairChecked(i, j)) return true;
          if (best.distance < kInfinity &&
              spheresApart(sph[static_cast<std::size_t>(i)], sph[static_cast<std::size_t>(j)], best.distance))
            return true;
          const PairDistance d = capsuleDistance(caps[static_cast<std::size_t>(i)], caps[static_cast<std::size_t>(j)]);
          if (d.distance < best.distance) {
            best.distance = d.distance;
            best.capsule = i;
            best.obstacle = -1;
            best.other_capsule = j;
            best.on_robot = d.on_robot;
            best.on_other = d.on_other;
          }
          return true;
        });
      });
  return best;
}

// Per capsule, the smallest signed distance to any obstacle when below the (finite) cutoff, as
// CollisionWorld::nearest gives it, with one broad-phase query per section instead of one per
// capsule: the obstacles whose boxes come within the cutoff of the section's capsules' box
// (per axis: a superset of those within the cutoff of any of its capsules), then per capsule
// the exact distance of each candidate whose box is not already farther than the best so far.
// Same minimum as nearest (the order of visits cannot change a minimum).
void CollisionChecker::obstacleClearances(const std::vector<Capsule>& caps, double cutoff, std::vector<int>& candidates,
                                          std::vector<double>& out, std::vector<int>* who) const {
  visitSectionCandidates(caps, std::max(cutoff, 0.0), candidates, [&](int ci, const Capsule& c, const Aabb& box) {
    double best = cutoff;  // only distances below the cutoff count
    int found = -1;
    for (const int i : candidates) {
      if (gapAtLeast(box, world_->bounds(i), best)) continue;
      const double d = world_->signedDistance(c, i, best);
      if (d < best) {
        best = d;
        found = i;
      }
    }
    if (found >= 0) {
      out[static_cast<std::size_t>(ci)] = best;
      if (who) (*who)[static_cast<std::size_t>(ci)] = found;
    }
    return true;
  });
}

template <class Visit>
bool CollisionChecker::visitSectionCandidates(const std::vector<Capsule>& caps, double grow, std::vector<int>& candidates,
                                              Visit&& visit) const {
  const AabbTree& tree = world_->broadPhase();
  const int per = options_.capsules_per_section, n = static_cast<int>(caps.size());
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
      if (!visit(ci, c, capsuleBounds(c))) return false;
    }
  }
  return true;
}

void CollisionChecker::capsuleClearances(const Eigen::VectorXd& q, Scratch& scratch, double cutoff,
                                         std::vector<double>& out) const {
  clearances(q, scratch, cutoff, out, nullptr);
}

bool CollisionChecker::withinMargin(const Eigen::VectorXd& q, Scratch& scratch, double margin) const {
  if (!std::isfinite(margin)) throw ParameterError("margin", "must be a finite number of mm");
  updateChain(q, scratch);
  const auto& caps = scratch.capsules;
  const auto& sph = scratch.spheres;
  // The skips compare lower bounds computed from boxes and bounding spheres, which can round a
  // few ulps above the distance they bound: they skip only beyond a nanometre above the margin,
  // so no pair whose computed distance is below the margin is ever skipped (the distances
  // themselves are compared with the margin exactly).
  const double skip = margin + 1e-6 + 1e-9 * std::abs(margin);
  // Obstacles: the per-section broad phase of obstacleClearances, stopping at the first
  // distance below the margin.
  if (!world_->empty() &&
      !visitSectionCandidates(caps, std::max(skip, 0.0), scratch.candidates, [&](int, const Capsule& c, const Aabb& box) {
        for (const int i : scratch.candidates) {
          if (gapAtLeast(box, world_->bounds(i), skip)) continue;
          if (world_->signedDistance(c, i, margin) < margin) return false;  // within: stop
        }
        return true;
      }))
    return true;
  if (chain_tree_.empty()) return false;
  const auto& boxes = scratch.chain_boxes;
  return !visitSelfLeaves(
      scratch,
      [&](int a, int b) {
        return boxesApart(boxes[static_cast<std::size_t>(a)], boxes[static_cast<std::size_t>(b)], skip);
      },
      [&](const ChainNode& a, const ChainNode& b) {
        return forCheckedPairs(a.first, a.last, b.first, b.last, &a == &b, [&](int i, int j) {
          if (!pairChecked(i, j)) return true;
          if (spheresApart(sph[static_cast<std::size_t>(i)], sph[static_cast<std::size_t>(j)], skip)) return true;
          const PairDistance d = capsuleDistance(caps[static_cast<std::size_t>(i)], caps[static_cast<std::size_t>(j)]);
          return !(d.distance < margin);
        });
      });
}

void CollisionChecker::capsuleContacts(const Eigen::VectorXd& q, Scratch& scratch, double cutoff,
                                       std::vector<double>& out, std::vector<CapsuleContact>& contacts) const {
  clearances(q, scratch, cutoff, out, &scratch.pairs);
  const auto& caps = scratch.capsules;
  contacts.assign(caps.size(), CapsuleContact{});
  for (std::size_t ci = 0; ci < caps.size(); ++ci) {
    if (!(out[ci] < cutoff)) continue;
    const int w = scratch.pairs[ci];
    CapsuleContact& k = contacts[ci];
    if (w >= 0) {
      k = world_->contact(caps[ci], w);
    } else if (w <= -2) {
      // The self pair's closest points, as capsuleDistance finds them; the normal from the
      // other capsule's core to this one's.
      const auto j = static_cast<std::size_t>(-2 - w);
      Eigen::Vector3d p, p_other;
      detail::closestSegmentSegment(caps[ci].a, caps[ci].b, caps[j].a, caps[j].b, p, p_other);
      k.other_capsule = static_cast<int>(j);
      k.s = segmentParameter(p, caps[ci].a, caps[ci].b);
      k.other_s = segmentParameter(p_other, caps[j].a, caps[j].b);
      k.normal = unitOrZero(p, p_other);
    }
    k.distance = out[ci];
  }
}

void CollisionChecker::clearances(const Eigen::VectorXd& q, Scratch& scratch, double cutoff, std::vector<double>& out,
                                  std::vector<int>* who) const {
  updateChain(q, scratch);
  const auto& caps = scratch.capsules;
  const auto& sph = scratch.spheres;
  out.assign(static_cast<std::size_t>(num_capsules_), kInfinity);
  if (who) who->assign(static_cast<std::size_t>(num_capsules_), -1);
  if (!world_->empty()) {
    if (std::isfinite(cutoff)) {
      obstacleClearances(caps, cutoff, scratch.candidates, out, who);
    } else {
      for (std::size_t ci = 0; ci < caps.size(); ++ci) {
        int obstacle = -1;
        out[ci] = world_->nearest(caps[ci], cutoff, &obstacle).distance;
        if (who) (*who)[ci] = obstacle;
      }
    }
  }
  if (chain_tree_.empty()) return;
  // Self pairs: a node pair is skipped unless its boxes could come below the cutoff and improve
  // an entry below them (chain_bounds: the largest entry per node, kept up to date upwards).
  const auto& boxes = scratch.chain_boxes;
  auto& bounds = scratch.chain_bounds;
  bounds.resize(chain_tree_.size());
  for (std::size_t k = chain_tree_.size(); k-- > 0;) {
    const ChainNode& n = chain_tree_[k];
    if (n.left >= 0) {
      bounds[k] = std::max(bounds[static_cast<std::size_t>(n.left)], bounds[static_cast<std::size_t>(n.right)]);
    } else {
      bounds[k] = -kInfinity;
      for (int i = n.first; i < n.last; ++i) bounds[k] = std::max(bounds[k], out[static_cast<std::size_t>(i)]);
    }
  }
  auto refresh = [&](const ChainNode& leaf) {
    auto k = static_cast<std::size_t>(&leaf - chain_tree_.data());
    double m = -kInfinity;
    for (int i = leaf.first; i < leaf.last; ++i) m = std::max(m, out[static_cast<std::size_t>(i)]);
    bounds[k] = m;
    for (int p = leaf.parent; p >= 0; p = chain_tree_[static_cast<std::size_t>(p)].parent) {
      const ChainNode& n = chain_tree_[static_cast<std::size_t>(p)];
      const double v = std::max(bounds[static_cast<std::size_t>(n.left)], bounds[static_cast<std::size_t>(n.right)]);
      if (v == bounds[static_cast<std::size_t>(p)]) break;
      bounds[static_cast<std::size_t>(p)] = v;
    }
  };
  visitSelfLeaves(
      scratch,
      [&](int a, int b) {
        const double gap =
            std::min(cutoff, std::max(bounds[static_cast<std::size_t>(a)], bounds[static_cast<std::size_t>(b)]));
        return boxesApart(boxes[static_cast<std::size_t>(a)], boxes[static_cast<std::size_t>(b)], gap);
      },
      [&](const ChainNode& na, const ChainNode& nb) {
        forCheckedPairs(na.first, na.last, nb.first, nb.last, &na == &nb, [&](int i, int j) {
          if (!pairChecked(i, j)) return true;
          const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
          // Skip unless the pair could come below the cutoff and improve one of its two entries.
          if (spheresApart(sph[a], sph[b], std::min(cutoff, std::max(out[a], out[b])))) return true;
          const double d = capsuleDistance(caps[a], caps[b]).distance;
          if (d < cutoff) {
            if (d < out[a]) {
              out[a] = d;
              if (who) (*who)[a] = -2 - j;
            }
            if (d < out[b]) {
              out[b] = d;
              if (who) (*who)[b] = -2 - i;
            }
          }
          return true;
        });
        refresh(na);
        if (&na != &nb) refresh(nb);
        return true;
      });
}

}  // namespace arcik
