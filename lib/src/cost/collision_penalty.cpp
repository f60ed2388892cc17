#include "arcik/cost/collision_penalty.hpp"

#include <algorithm>
#include <cmath>

#include "arcik/errors.hpp"
#include "arcik/kinematics/capsule_chain.hpp"
#include "kinematics/fk_internal.hpp"

namespace arcik {

CollisionPenalty::CollisionPenalty(std::shared_ptr<const CollisionChecker> checker) : checker_(std::move(checker)) {
  if (!checker_) throw ParameterError("checker", "must not be null");
  const CollisionOptions& o = checker_->options();
  require(o.penalty_weight > 0.0, "CollisionOptions::penalty_weight", "must be > 0 for a collision penalty");
  sqrt_weight_ = std::sqrt(o.penalty_weight);
  margin_ = o.safety_margin;
}

CollisionPenalty::Scratch::Scratch(const CollisionPenalty& penalty)
    : checker_(penalty.checker_),
      sqrt_weight_(penalty.sqrt_weight_),
      margin_(penalty.margin_),
      query_(checker_->makeScratch()) {
  clearance_.reserve(static_cast<std::size_t>(checker_->numCapsules()));
  const Robot& robot = checker_->robot();
  variable_section_.assign(static_cast<std::size_t>(robot.numVariables()), 0);
  for (int k = 0; k < robot.numSections(); ++k)
    for (const int i : {robot.thetaIndex(k), robot.phiIndex(k), robot.lengthIndex(k)})
      if (i >= 0) variable_section_[static_cast<std::size_t>(i)] = k;
}

void CollisionPenalty::Scratch::residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& /*tip*/,
                                          Eigen::Ref<Eigen::VectorXd> out) {
  // Clearances at or above the margin give 0 whatever their value: let the query stop there.
  checker_->capsuleClearances(q, query_, margin_, clearance_);
  for (int i = 0; i < out.size(); ++i)
    out[i] = sqrt_weight_ * std::max(0.0, margin_ - clearance_[static_cast<std::size_t>(i)]);
}

bool CollisionPenalty::Scratch::residualsAndJacobian(const Eigen::VectorXd& q, const Eigen::Vector3d& /*tip*/,
                                                     Eigen::Ref<Eigen::VectorXd> out, Eigen::Ref<Eigen::MatrixXd> jac) {
  checker_->capsuleContacts(q, query_, margin_, clearance_, contacts_);
  // The capsules within the margin, and the last section they (or their self-pair partners)
  // lie in: the variables of later sections move none of them.
  active_.clear();
  int last_section = -1;
  for (int i = 0; i < out.size(); ++i) {
    const double d = clearance_[static_cast<std::size_t>(i)];
    out[i] = sqrt_weight_ * std::max(0.0, margin_ - d);
    if (out[i] > 0.0) {
      active_.push_back(i);
      const CapsuleContact& c = contacts_[static_cast<std::size_t>(i)];
      last_section = std::max(last_section, query_.capsules[static_cast<std::size_t>(i)].section);
      if (c.other_capsule >= 0)
        last_section = std::max(last_section, query_.capsules[static_cast<std::size_t>(c.other_capsule)].section);
    }
  }
  jac.setZero();
  if (active_.empty()) return true;
  // Column j: central differences of the chain alone, at q +- h e_j (the chain's closed form
  // is smooth and defined a step beyond the bounds too). Variable j moves its own section's
  // capsules, and every later one rigidly with that section's end frame: only that section is
  // recomputed (O(capsules per section) per column, whatever the robot's length).
  const Robot& robot = checker_->robot();
  const int per = checker_->options().capsules_per_section;
  const CollisionWorld& world = checker_->world();
  const std::vector<Capsule>& chain = query_.capsules;
  // The section frames at q: base_r_[k], base_p_[k] of section k (and its end at k + 1).
  base_r_.resize(static_cast<std::size_t>(last_section) + 2);
  base_p_.resize(static_cast<std::size_t>(last_section) + 2);
  base_r_[0] = robot.base().linear();
  base_p_[0] = robot.base().translation();
  section_.resize(static_cast<std::size_t>(per));
  for (int k = 0; k <= last_section; ++k) {
    Eigen::Matrix3d r = base_r_[static_cast<std::size_t>(k)];
    Eigen::Vector3d p = base_p_[static_cast<std::size_t>(k)];
    detail::sectionCapsules(robot, q, k, per, r, p, section_.data());
    base_r_[static_cast<std::size_t>(k) + 1] = r;
    base_p_[static_cast<std::size_t>(k) + 1] = p;
  }
  plus_.resize(static_cast<std::size_t>(per));
  minus_.resize(static_cast<std::size_t>(per));
  qh_ = q;
  for (int j = 0; j < q.size(); ++j) {
    const int sec = variable_section_[static_cast<std::size_t>(j)];
    if (sec > last_section) continue;
    const auto base = static_cast<std::size_t>(sec);
    const double h = 1e-5 * std::max(1.0, robot.upperBounds()[j] - robot.lowerBounds()[j]);
    Eigen::Matrix3d r_plus = base_r_[base], r_minus = base_r_[base];
    Eigen::Vector3d p_plus = base_p_[base], p_minus = base_p_[base];
    qh_[j] = q[j] + h;
    detail::sectionCapsules(robot, qh_, sec, per, r_plus, p_plus, plus_.data());
    qh_[j] = q[j] - h;
    detail::sectionCapsules(robot, qh_, sec, per, r_minus, p_minus, minus_.data());
    qh_[j] = q[j];
    // The rigid motions of the later sections: x -> r' r_end^T (x - p_end) + p'.
    const Eigen::Matrix3d& r_end = base_r_[base + 1];
    const Eigen::Vector3d& p_end = base_p_[base + 1];
    const Eigen::Matrix3d turn_plus = r_plus * r_end.transpose(), turn_minus = r_minus * r_end.transpose();
    // Capsule k at q + h e_j (sign +1) or q - h e_j (-1).
    auto moved = [&](std::size_t k, int sign) -> Capsule {
      const Capsule& c = chain[k];
      if (c.section < sec) return c;
      if (c.section == sec) return (sign > 0 ? plus_ : minus_)[k - base * static_cast<std::size_t>(per)];
      Capsule m = c;
      const Eigen::Matrix3d& turn = sign > 0 ? turn_plus : turn_minus;
      const Eigen::Vector3d& p = sign > 0 ? p_plus : p_minus;
      m.a = turn * (c.a - p_end) + p;
      m.b = turn * (c.b - p_end) + p;
      return m;
    };
    auto at = [](const Capsule& c, double s) -> Eigen::Vector3d { return (1.0 - s) * c.a + s * c.b; };
    for (const int i : active_) {
      const auto k = static_cast<std::size_t>(i);
      const CapsuleContact& c = contacts_[k];
      const Capsule kp = moved(k, 1), km = moved(k, -1);
      double dd;
      if (!c.gradient) {  // the pair's own distance, differenced (two narrow-phase calls)
        dd = world.distance(kp, c.obstacle).distance - world.distance(km, c.obstacle).distance;
      } else {
        dd = c.normal.dot(at(kp, c.s) - at(km, c.s)) - (kp.radius - km.radius);
        if (c.other_capsule >= 0) {
          const auto o = static_cast<std::size_t>(c.other_capsule);
          const Capsule op = moved(o, 1), om = moved(o, -1);
          dd -= c.normal.dot(at(op, c.other_s) - at(om, c.other_s)) + (op.radius - om.radius);
        }
      }
      jac(i, j) = -sqrt_weight_ * dd / (2.0 * h);
    }
  }
  return true;
}

void CollisionPenalty::residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip,
                                 Eigen::Ref<Eigen::VectorXd> out) const {
  Scratch(*this).residuals(q, tip, out);
}

bool CollisionPenalty::satisfied(const Eigen::Ref<const Eigen::VectorXd>& residuals) const {
  if (margin_ > 0.0) return (residuals.array() < sqrt_weight_ * margin_).all();
  return (residuals.array() == 0.0).all();
}

}  // namespace arcik
