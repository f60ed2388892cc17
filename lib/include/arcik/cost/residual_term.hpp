#pragma once
// The interface of an objective term: a least-squares residual r_t(q) added to the IK
// objective f(q) = 1/2 ||x_d - x(q)||^2 + sum_t 1/2 ||r_t(q)||^2 (ik/problem.hpp).
//
// Per-thread buffers. A term that needs mutable buffers (the collision penalty's query
// scratch) returns them from makeScratch() as its own TermScratch subclass, which evaluates the
// term: the buffers keep their type, and nothing casts a base pointer back to it. A term
// without buffers only implements residuals(); the default scratch forwards to it.

#include <Eigen/Core>
#include <memory>
#include <string>

namespace arcik {

// Per-thread evaluator of one term, owning that term's mutable buffers. Created by
// ResidualTerm::makeScratch(); it holds (shares) whatever of its term it needs, so it may
// outlive the term.
// Thread safety: not thread-safe; one object per thread (scratch state).
class TermScratch {
 public:
  virtual ~TermScratch() = default;
  // The term's residuals at q (tip = FK tip position of q, already computed) into out
  // (ResidualTerm::size() entries).
  virtual void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out) = 0;
  // For a term with an analytic Jacobian: its residuals at q into `out`, as residuals() writes
  // them, and d(out)/dq into `jac` (size() x q.size()); returns true. The default returns false
  // and writes nothing: callers then take forward differences of residuals().
  virtual bool residualsAndJacobian(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out,
                                    Eigen::Ref<Eigen::MatrixXd> jac) {
    (void)q, (void)tip, (void)out, (void)jac;
    return false;
  }
};

// An extra term of the objective.
// Thread safety: immutable after construction; const members may be called from any number of threads.
class ResidualTerm {
 public:
  virtual ~ResidualTerm() = default;
  virtual std::string name() const = 0;
  // Number of residuals this term writes.
  virtual int size() const = 0;
  // The residuals at q, with buffers of the call's own (terms with buffers create a scratch
  // per call here: evaluations in a loop go through makeScratch()).
  virtual void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out) const = 0;
  // This term's per-thread evaluator; null (the default) for a term without buffers.
  virtual std::unique_ptr<TermScratch> makeScratch() const { return nullptr; }
  // Whether residuals this term wrote satisfy it as a constraint (a penalty at zero). Soft
  // objectives (closeness to a seed) are always satisfied.
  virtual bool satisfied(const Eigen::Ref<const Eigen::VectorXd>& residuals) const {
    (void)residuals;
    return true;
  }
};

}  // namespace arcik
