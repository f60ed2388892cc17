#pragma once
// A static bounding-volume hierarchy over axis-aligned boxes: the broad phase of a
// CollisionWorld. Built once (median splits, deterministic), then immutable, so any number of
// threads may query it at once; queries use a fixed-size stack and never allocate.
//
// Own tree instead of an FCL broad-phase manager: FCL's managers keep query state in the
// manager and do not document their const queries as thread-safe.

#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace arcik {

using Aabb = Eigen::AlignedBox3d;

// Euclidean distance between two boxes (0 when they overlap or touch).
inline double aabbDistance(const Aabb& a, const Aabb& b) {
  const Eigen::Vector3d gap = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0);
  return gap.norm();
}
inline bool aabbOverlap(const Aabb& a, const Aabb& b) {
  return (a.min().array() <= b.max().array()).all() && (b.min().array() <= a.max().array()).all();
}

// Thread safety: immutable after construction; const members may be called from any number of threads.
class AabbTree {
 public:
  AabbTree() = default;
  // Boxes must not be empty (min <= max); their indices are what queries report.
  explicit AabbTree(const std::vector<Aabb>& boxes);

  int size() const { return static_cast<int>(boxes_.size()); }
  const Aabb& box(int i) const { return boxes_[static_cast<std::size_t>(i)]; }
  int depth() const { return depth_; }

  // Calls f(i) for every box overlapping `query`, until f returns false. Returns false when
  // f stopped the visit.
  template <class F>
  bool visitOverlaps(const Aabb& query, F&& f) const;

  // Branch and bound for signed-distance minimisation: visits boxes nearer-subtree first and
  // calls best = f(i) for every box i that could still hold a value below `best`, i.e. unless
  // its distance to `query` is > 0 and >= best. (A box overlapping the query is always visited:
  // a penetration can be deeper than the current best.) Returns the final best.
  template <class F>
  double visitNear(const Aabb& query, double best, F&& f) const;

 private:
  struct Node {
    Aabb box;
    int first = 0;   // leaf: first entry of order_; inner: index of the left child (right = left+1)
    int count = 0;   // leaf: number of boxes (> 0); inner: 0
  };
  void build(int node, int begin, int end, int level);

  std::vector<Aabb> boxes_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
  int depth_ = 0;
  static constexpr int kLeafSize = 4;
  static constexpr int kMaxStack = 128;  // median splits: depth ~ log2(n / kLeafSize) + 1
};

template <class F>
bool AabbTree::visitOverlaps(const Aabb& query, F&& f) const {
  if (nodes_.empty()) return true;
  std::array<int, kMaxStack> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
    if (!aabbOverlap(n.box, query)) continue;
    if (n.count > 0) {
      for (int k = n.first; k < n.first + n.count; ++k) {
        const int i = order_[static_cast<std::size_t>(k)];
        if (aabbOverlap(boxes_[static_cast<std::size_t>(i)], query) && !f(i)) return false;
      }
    } else {
      stack[top++] = n.first + 1;
      stack[top++] = n.first;
    }
  }
  return true;
}

template <class F>
double AabbTree::visitNear(const Aabb& query, double best, F&& f) const {
  if (nodes_.empty()) return best;
  auto pruned = [&](double lb) { return lb > 0.0 && lb >= best; };
  std::array<int, kMaxStack> stack;
  std::array<double, kMaxStack> bound;
  int top = 0;
  stack[top] = 0;
  bound[top++] = aabbDistance(nodes_[0].box, query);
  while (top > 0) {
    --top;
    if (pruned(bound[top])) continue;
    const Node& n = nodes_[static_cast<std::size_t>(stack[top])];
    if (n.count > 0) {
      for (int k = n.first; k < n.first + n.count; ++k) {
        const int i = order_[static_cast<std::size_t>(k)];
        if (!pruned(aabbDistance(boxes_[static_cast<std::size_t>(i)], query))) best = f(i);
      }
    } else {
      const int l = n.first, r = n.first + 1;
      const double dl = aabbDistance(nodes_[static_cast<std::size_t>(l)].box, query);
      const double dr = aabbDistance(nodes_[static_cast<std::size_t>(r)].box, query);
      // Push the farther child first so the nearer one is searched first and tightens best.
      const bool left_first = dl <= dr;
      stack[top] = left_first ? r : l;
      bound[top++] = left_first ? dr : dl;
      stack[top] = left_first ? l : r;
      bound[top++] = left_first ? dl : dr;
    }
  }
  return best;
}

}  // namespace arcik
