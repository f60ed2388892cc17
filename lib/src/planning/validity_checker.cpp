#include "arcik/planning/validity_checker.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <queue>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/ik/solver.hpp"
#include "arcik/model/tendon.hpp"
#include "arcik/planning/state_space.hpp"

namespace arcik {

double tubeLipschitz(const Robot& robot) {
  double r_max = 0.0;
  for (const auto& s : robot.sections()) r_max = std::max(r_max, s.radius);
  double sum = 0.0, remaining = robot.totalLength();
  for (int k = 0; k < robot.numSections(); ++k) {
    const double l = remaining + r_max;  // theta_k moves points beyond the section start
    sum += l * l;
    if (robot.phiIndex(k) >= 0) sum += l * l;
    if (robot.lengthIndex(k) >= 0) sum += 1.0;  // a unit of length moves any point by at most a unit
    remaining -= robot.section(k).longest();
  }
  return std::sqrt(sum);
}

double motionStep(const Robot& robot, double delta_mm) {
  require(std::isfinite(delta_mm) && delta_mm > 0.0, "motion_tolerance_mm", "must be a finite number > 0");
  return 2.0 * delta_mm / tubeLipschitz(robot);
}

// Collision scratch buffers shared out to whichever thread asks (a tiny mutex-guarded pool).
class CollisionValidityChecker::ScratchPool {
 public:
  // Thread safety: thread-safe (the free list is guarded by a mutex); a Lease belongs to one thread.
  explicit ScratchPool(std::shared_ptr<const CollisionChecker> checker) : checker_(std::move(checker)) {}
  struct Lease {
    ScratchPool* pool;
    std::unique_ptr<CollisionChecker::Scratch> scratch;
    ~Lease() { pool->giveBack(std::move(scratch)); }
    CollisionChecker::Scratch& operator*() { return *scratch; }
  };
  Lease borrow();
  const CollisionChecker& checker() const { return *checker_; }

 private:
  void giveBack(std::unique_ptr<CollisionChecker::Scratch> s);
  std::shared_ptr<const CollisionChecker> checker_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<CollisionChecker::Scratch>> free_;
};

CollisionValidityChecker::ScratchPool::Lease CollisionValidityChecker::ScratchPool::borrow() {
  std::unique_ptr<CollisionChecker::Scratch> s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!free_.empty()) {
      s = std::move(free_.back());
      free_.pop_back();
    }
  }
  if (!s) s = std::make_unique<CollisionChecker::Scratch>(checker_->makeScratch());
  return Lease{this, std::move(s)};
}

void CollisionValidityChecker::ScratchPool::giveBack(std::unique_ptr<CollisionChecker::Scratch> s) {
  if (!s) return;
  std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(std::move(s));
}

CollisionValidityChecker::CollisionValidityChecker(const ompl::base::SpaceInformationPtr& si,
                                                   std::shared_ptr<const CollisionChecker> checker, double margin_mm)
    : ompl::base::StateValidityChecker(si),
      margin_(margin_mm),
      above_margin_(std::nextafter(margin_mm, kInfinity)),
      dim_(static_cast<int>(si->getStateDimension())),
      pool_(std::make_unique<ScratchPool>(checker ? checker : throw ParameterError("checker", "must not be null"))) {
  require(std::isfinite(margin_mm) && margin_mm >= 0.0, "margin_mm", "must be a finite number >= 0");
  if (pool_->checker().robot().numVariables() != dim_)
    throw ParameterError("checker", "its robot has " + std::to_string(pool_->checker().robot().numVariables()) +
                                        " variables; the state space has " + std::to_string(dim_));
  specs_.clearanceComputationType = ompl::base::StateValidityCheckerSpecs::EXACT;
}

CollisionValidityChecker::~CollisionValidityChecker() = default;

const CollisionChecker& CollisionValidityChecker::checker() const { return pool_->checker(); }

bool CollisionValidityChecker::isValid(const Eigen::VectorXd& q) const {
  const Robot& robot = pool_->checker().robot();
  if (!robot.withinBounds(q) || !withinTendonLimits(robot, q)) return false;
  auto lease = pool_->borrow();
  if (margin_ == 0.0) return !pool_->checker().inCollision(q, *lease);
  // clearance > margin, i.e. no pair at or below it: no pair below the next double up. The
  // early-exit test stops at the first pair that decides it, where the clearance query finds
  // the minimum (and both skip by bounds that can round a few ulps: only then can they differ).
  if (!std::isfinite(above_margin_)) return pool_->checker().clearance(q, *lease) > margin_;
  return !pool_->checker().withinMargin(q, *lease, above_margin_);
}

double CollisionValidityChecker::clearance(const Eigen::VectorXd& q) const {
  auto lease = pool_->borrow();
  return std::min(pool_->checker().clearance(q, *lease), 1e9);
}

bool CollisionValidityChecker::isValid(const ompl::base::State* state) const {
  return isValid(toConfiguration(state, dim_));
}

double CollisionValidityChecker::clearance(const ompl::base::State* state) const {
  return clearance(toConfiguration(state, dim_));
}

TubeMotionValidator::TubeMotionValidator(const ompl::base::SpaceInformationPtr& si, double step_rad,
                                         const std::atomic<bool>* stop)
    : ompl::base::MotionValidator(si), step_(step_rad), stop_(stop) {
  require(std::isfinite(step_rad) && step_rad > 0.0, "step_rad", "must be a finite number > 0");
}

bool TubeMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const {
  if (!si_->isValid(s2)) return false;
  const int n = static_cast<int>(std::ceil(si_->distance(s1, s2) / step_));
  if (n < 2) return true;
  // Bisection order: the midpoints of ever finer halves, so a collision is usually found early.
  ompl::base::State* test = si_->allocState();
  std::queue<std::pair<int, int>> q;
  q.emplace(1, n - 1);
  bool ok = true;
  while (ok && !q.empty()) {
    const auto [lo, hi] = q.front();
    q.pop();
    const int mid = (lo + hi) / 2;
    si_->getStateSpace()->interpolate(s1, s2, static_cast<double>(mid) / n, test);
    if (stopRequested(stop_) || !si_->isValid(test)) ok = false;
    if (lo < mid) q.emplace(lo, mid - 1);
    if (mid < hi) q.emplace(mid + 1, hi);
  }
  si_->freeState(test);
  return ok;
}

bool TubeMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                      std::pair<ompl::base::State*, double>& last_valid) const {
  // In order from s1, so the last valid state is known when one fails.
  const int n = std::max(1, static_cast<int>(std::ceil(si_->distance(s1, s2) / step_)));
  ompl::base::State* test = si_->allocState();
  bool ok = true;
  int j = 1;
  for (; j <= n; ++j) {
    si_->getStateSpace()->interpolate(s1, s2, static_cast<double>(j) / n, test);
    if (stopRequested(stop_) || !si_->isValid(test)) {
      ok = false;
      break;
    }
  }
  if (!ok) {
    last_valid.second = static_cast<double>(j - 1) / n;
    if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
  }
  si_->freeState(test);
  return ok;
}

}  // namespace arcik
