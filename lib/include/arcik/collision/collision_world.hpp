#pragma once
// Obstacles turned into collision geometry once, then shared read-only between threads, and
// the robot checker that queries them with per-thread scratch.
//
// Narrow phase: arcik's own exact distances, allocation-free. Spheres and capsules against the
// robot's capsules in closed form (segment-segment closest points, Ericson 2005, 5.1.9); boxes
// and cylinders by a 1-D minimisation: their convex signed distance function minimised along
// the capsule axis by golden-section search (to ~1e-12 mm, docs/collision.md). Meshes: a
// static bounding-box hierarchy over the triangles, searched by branch and bound, the leaves by
// an exact segment-triangle distance. No FCL distance or collision query is called, so no
// input reaches FCL 0.7's libccd GJK, which Debian builds with its assertions on and which
// aborts the process on some touching configurations.
// Broad phase: a static AabbTree over the obstacles' world boxes; self pairs: a bounding-box
// tree over the capsule chain, rebuilt per query in the Scratch.
// The geometry stays behind a pimpl.
//
// Thread safety: a CollisionWorld and a CollisionChecker are immutable after construction and
// their const queries may run concurrently; each thread passes its own Scratch.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "arcik/collision/aabb_tree.hpp"
#include "arcik/collision/collision_options.hpp"
#include "arcik/collision/obstacle.hpp"
#include "arcik/kinematics/capsule_chain.hpp"
#include "arcik/model/robot.hpp"

namespace arcik {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A signed distance with the two points realising it (world frame, mm). Negative distance:
// penetration depth estimate (see docs/collision.md for its accuracy per shape).
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct PairDistance {
  double distance = kInfinity;
  Eigen::Vector3d on_robot = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_other = Eigen::Vector3d::Zero();
};

// A capsule's nearest pair and how its signed distance changes to first order, for analytic
// gradients (the collision penalty's Jacobian). The distance is realised at the point
// a + s (b - a) of the capsule's axis; moving that point by dp and the capsule's radius by dR
// changes it by normal . dp - dR (envelope theorem: the closest points are stationary). For a
// self pair the other capsule's axis point at other_s, moving by dp', and its radius by dR',
// add -normal . dp' - dR'. normal is a unit vector, or 0 where two axes touch or cross.
// gradient is false where this first-order change does not hold: an axis inside a box or a
// cylinder (the distance along it has a kink where two faces tie) or crossing a mesh; callers
// then difference the pair's distance instead.
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct CapsuleContact {
  double distance = kInfinity;  // signed, mm; kInfinity: nothing below the query's cutoff
  int obstacle = -1;            // obstacle index, or -1
  int other_capsule = -1;       // self pair: the other capsule, else -1
  double s = 0.0, other_s = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  bool gradient = true;
};

// Thread safety: immutable after construction; const members may be called from any number of threads.
class CollisionWorld {
 public:
  // Validates every obstacle (ParameterError naming the field and "obstacles[i]") and builds
  // its geometry and the broad phase. Meshes are shared, not copied: a mesh must not change
  // while a world holds it (Obstacle::mesh is a shared_ptr<const>).
  explicit CollisionWorld(std::vector<Obstacle> obstacles = {});
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  int size() const { return static_cast<int>(obstacles_.size()); }
  bool empty() const { return obstacles_.empty(); }
  // World-frame bounding box of obstacle i and the broad phase over all of them.
  const Aabb& bounds(int i) const { return tree_.box(i); }
  const AabbTree& broadPhase() const { return tree_; }

  // Signed distance between a capsule and obstacle i (spheres, capsules: closed form; boxes,
  // cylinders: minimised along the axis; meshes: the axis-triangle distance minus the radius;
  // docs/collision.md). Exact, bit for bit the same, whenever it is
  // below `bound`; otherwise a value >= bound (kInfinity when a mesh holds nothing below it):
  // a bound lets the mesh search prune.
  PairDistance distance(const Capsule& c, int i, double bound = kInfinity) const;
  // distance(c, i, bound).distance, bit for bit, without the witness points (cheaper for
  // spheres and capsules: the clearance queries' inner loop).
  double signedDistance(const Capsule& c, int i, double bound = kInfinity) const;
  // distance(c, i) with its first-order change (CapsuleContact; obstacle = i).
  CapsuleContact contact(const Capsule& c, int i) const;
  // Whether the capsule touches or penetrates obstacle i (distance <= 0).
  bool intersects(const Capsule& c, int i) const;

  // Any obstacle intersecting the capsule? (broad phase + narrow phase, early exit)
  bool inCollision(const Capsule& c) const;
  // The smallest signed distance from the capsule to any obstacle, exact when below `cutoff`;
  // otherwise `distance` is kInfinity (nothing within cutoff). `obstacle` receives its index
  // (-1 when none).
  PairDistance nearest(const Capsule& c, double cutoff = kInfinity, int* obstacle = nullptr) const;

 private:
  struct Impl;
  std::vector<Obstacle> obstacles_;
  AabbTree tree_;
  std::unique_ptr<const Impl> impl_;
};

// Bounding box of a capsule.
inline Aabb capsuleBounds(const Capsule& c) {
  return Aabb(c.a.cwiseMin(c.b).array() - c.radius, c.a.cwiseMax(c.b).array() + c.radius);
}

// The closest pair found by a clearance query.
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct ClosestPair {
  double distance = kInfinity;  // signed, mm; kInfinity when there was nothing to check
  int capsule = -1;             // index in the capsule chain
  int obstacle = -1;            // obstacle index, or -1 for a self pair (or none)
  int other_capsule = -1;       // self pair: the other capsule, else -1
  Eigen::Vector3d on_robot = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_other = Eigen::Vector3d::Zero();
  bool self() const { return other_capsule >= 0; }
};

// Checks one robot against a world. Self-collision exclusion: capsules i < j are checked
// against each other only when the backbone arc length between them (from the end of i to the
// start of j) is at least 2 (r_i + r_j), with r the sections' tube radii, and j > i + 1.
// Closer capsules are neighbours along the tube, which no smooth bend can make collide
// (docs/collision.md). The rule is kept per capsule (O(capsules)), never as a list of pairs.
// Thread safety: immutable after construction; const members may be called from any number of threads
// (each passing its own Scratch).
class CollisionChecker {
 public:
  // Validates the options; robot and world are shared (the Robot-value form makes a robot of
  // its own). A checker belongs to the robot object it holds: solveCollisionAware and
  // MotionPlanner compare robotPtr() with the problem's by identity.
  // ParameterError("CollisionOptions::capsules_per_section") when sections x capsules_per_section
  // exceeds kMaxCapsules; ParameterError("robot") for a null robot.
  CollisionChecker(std::shared_ptr<const Robot> robot, std::shared_ptr<const CollisionWorld> world,
                   CollisionOptions options = {});
  CollisionChecker(Robot robot, std::shared_ptr<const CollisionWorld> world, CollisionOptions options = {});

  const Robot& robot() const { return *robot_; }
  const std::shared_ptr<const Robot>& robotPtr() const { return robot_; }
  const CollisionWorld& world() const { return *world_; }
  const std::shared_ptr<const CollisionWorld>& worldPtr() const { return world_; }
  const CollisionOptions& options() const { return options_; }
  int numCapsules() const { return num_capsules_; }
  // Whether capsules i and j (either order, both in [0, numCapsules())) are checked against
  // each other: the exclusion rule above; false when options().self_collision is false.
  bool selfPairChecked(int i, int j) const;
  // How many pairs selfPairChecked accepts (counted at construction, not stored).
  std::int64_t numSelfPairs() const { return num_self_pairs_; }

  // Per-thread buffers. After a query, `capsules` holds the chain at the queried q.
  // Thread safety: not thread-safe; one object per thread (scratch state).
  struct Scratch {
    std::vector<Capsule> capsules;
    std::vector<Eigen::Vector4d> spheres;  // bounding sphere of each capsule (centre, radius)
    std::vector<int> candidates;           // broad-phase hits of one section (capsuleClearances)
    std::vector<Aabb> chain_boxes;         // self broad phase: each chain-tree node's box
    std::vector<double> chain_bounds;      // and the largest clearance below it (capsuleClearances)
    std::vector<int> pairs;                // capsuleContacts: the pair of each capsule's clearance
  };
  Scratch makeScratch() const;

  // Whether any capsule touches an obstacle or (when enabled) a non-excluded capsule. Early exit.
  bool inCollision(const Eigen::VectorXd& q, Scratch& scratch) const;
  // Whether some capsule comes closer than `margin` to an obstacle or a checked capsule: whether
  // some checked pair's signed distance (the same bits as every clearance query's) is below
  // `margin`; a clearance equal to the margin does not count. That is when capsuleClearances(q,
  // scratch, margin, out) has an entry below `margin` and the collision penalty at that margin is
  // not 0, except within rounding: their skips may drop a pair whose distance lies within a few
  // ulps of the cutoff, withinMargin's never do. Early exit at the first such pair: a rejection
  // test, cheapest where the answer is yes. ParameterError("margin") unless margin is finite.
  bool withinMargin(const Eigen::VectorXd& q, Scratch& scratch, double margin) const;
  // The minimum signed clearance over obstacles and self pairs (negative: penetration);
  // kInfinity when there is nothing to collide with.
  double clearance(const Eigen::VectorXd& q, Scratch& scratch) const { return closestPair(q, scratch).distance; }
  ClosestPair closestPair(const Eigen::VectorXd& q, Scratch& scratch) const;
  // out[i] = signed clearance of capsule i (obstacles and self pairs), exact when below
  // `cutoff`, kInfinity when nothing is within cutoff. `out` is resized (no allocation when
  // its capacity suffices).
  void capsuleClearances(const Eigen::VectorXd& q, Scratch& scratch, double cutoff, std::vector<double>& out) const;
  // capsuleClearances (`out` the same values, bit for bit) and, for every capsule whose
  // clearance is below the cutoff, the pair realising it with its first-order change
  // (contacts[i]; distance kInfinity for the others). The pair is the first found of the
  // smallest distance; where two pairs tie, either gives a valid one-sided gradient.
  void capsuleContacts(const Eigen::VectorXd& q, Scratch& scratch, double cutoff, std::vector<double>& out,
                       std::vector<CapsuleContact>& contacts) const;

  // Signed distance between two capsules of the chain (exact, closed form).
  static PairDistance capsuleDistance(const Capsule& a, const Capsule& b);

 private:
  std::shared_ptr<const Robot> robot_;
  std::shared_ptr<const CollisionWorld> world_;
  CollisionOptions options_;
  int num_capsules_ = 0;
  // The exclusion rule per capsule: i < j is checked iff j > i + 1 and
  // pair_key_[j] >= pair_threshold_[i] (s_start(j) - 2 r_j >= s_end(i) + 2 r_i, 1e-9 slack).
  std::vector<double> pair_key_, pair_threshold_;
  std::int64_t num_self_pairs_ = 0;
  // Self broad phase: a static binary tree over ranges of the chain (preorder, root 0); per
  // node the capsule range and the rule's bounds for it (largest key, smallest threshold).
  struct ChainNode {
    int first = 0, last = 0;     // capsules [first, last)
    int left = -1, right = -1;   // children (-1: leaf)
    int parent = -1;
    double max_key = 0.0, min_threshold = 0.0;
  };
  std::vector<ChainNode> chain_tree_;
  int chain_depth_ = 0;
  bool pairChecked(int i, int j) const {  // i < j
    return j > i + 1 && pair_key_[static_cast<std::size_t>(j)] >= pair_threshold_[static_cast<std::size_t>(i)];
  }
  void buildChainTree();
  void updateChainBoxes(Scratch& scratch) const;
  // Calls leaf(A, B) for every pair of chain-tree leaves (A before B, or A == B) that may hold
  // a checked pair and is not pruned by prune(A, B) (nodes); stops when leaf returns false.
  template <class Prune, class Leaf>
  bool visitSelfLeaves(const Scratch& scratch, Prune&& prune, Leaf&& leaf) const;
  void updateChain(const Eigen::VectorXd& q, Scratch& scratch) const;
  // `who`, when given, receives per capsule the pair of its entry in `out`: an obstacle index
  // >= 0, -2 - j for the self pair with capsule j, -1 for none.
  // Per section, the obstacles whose boxes overlap its capsules' box grown by `grow` (into
  // candidates), then visit(ci, capsule, its box) for each of the section's capsules when there
  // are any; stops and returns false when visit returns false. The broad phase of
  // obstacleClearances and withinMargin.
  template <class Visit>
  bool visitSectionCandidates(const std::vector<Capsule>& caps, double grow, std::vector<int>& candidates,
                              Visit&& visit) const;
  void obstacleClearances(const std::vector<Capsule>& caps, double cutoff, std::vector<int>& candidates,
                          std::vector<double>& out, std::vector<int>* who) const;
  void clearances(const Eigen::VectorXd& q, Scratch& scratch, double cutoff, std::vector<double>& out,
                  std::vector<int>* who) const;
};

}  // namespace arcik
