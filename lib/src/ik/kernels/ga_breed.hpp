#pragma once
// The GA's breeding kernel (internal: not installed). One generation's crossover and mutation,
// after selection, of every pair: SBX (Deb & Agrawal 1995) and polynomial mutation (Deb & Goyal
// 1996) in Deb's bounded forms (NSGA-II reference code, Deb et al. 2002). Every (pair, variable)
// is independent of the others, so the kernel runs the operators on SIMD lanes of variables;
// breedReference() is the same generation as a plain loop over pairs and variables, and the
// test "GA breeding kernel equals its scalar loop bit for bit" holds the two together.
// The scalar operators sbxVariable and polynomialMutation are tested against Deb's literal
// formulas (std::pow, his branches and divisions) within rounding.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "arcik/ik/solvers/ga.hpp"

namespace arcik::detail {

// Deb's bounded operators on one variable: SBX children c1 <= c2 of parents y1 < y2
// (y2 - y1 > 0) in [lb, ub] for the uniform u, and the polynomial mutation of y in [lb, ub]
// (lb < ub) for the uniform u. The kernel computes the same operations on lanes.
void sbxVariable(double y1, double y2, double lb, double ub, double eta_c, double u, double& c1, double& c2);
double polynomialMutation(double y, double lb, double ub, double eta_m, double u);

// x^(eta + 1) and x^(1 / (eta + 1)) for x in [0, 1], the powers of SBX and polynomial mutation.
// For an integer eta + 1 the power by repeated squaring and the roots of index 1-4 by sqrt / cbrt;
// roots of index 5 or more by fast_math's log and exp (within 1e-13 relative of std::pow);
// other exponents by std::pow. The lane forms are in ga_breed.cpp.
class EtaPower {
 public:
  explicit EtaPower(double eta);

 private:
  friend struct EtaPowerOps;
  double e_, inv_;
  int n_;  // eta + 1 when it is an integer (eta <= 1000 is validated), else 0
};

// One generation's breeding storage, sized once per solve: for pair p its parents and children
// (d values each, set by the caller) and its draws, variable j of pair p at p * d + j:
//   sbx_u   SBX's uniform u
//   crossed 1 where SBX is applied to the variable (0: the children copy the parents)
//   coin    1 where the two children are swapped after SBX
//   v1, v2  each child's mutation draw: mutated when v < p_m, with u = v / p_m (given v < p_m,
//           uniform in [0, 1): one draw decides and drives the mutation)
// SBX is skipped where the parents differ by at most 1e-14 (as in Deb's code); variables with
// lb == ub are never mutated. Children lie within [lb, ub].
// Thread safety: not thread-safe; one object per solve call (scratch state).
class GaBreeding {
 public:
  GaBreeding(const GaParams& params, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub, int pairs);
  GaBreeding(const GaBreeding&) = delete;  // the lane view points into this object
  GaBreeding& operator=(const GaBreeding&) = delete;

  int dim() const { return d_; }
  int pairs() const { return pairs_; }
  double mutationProbability() const { return pm_; }
  const double*& parent1(int p) { return parent1_[static_cast<std::size_t>(p)]; }
  const double*& parent2(int p) { return parent2_[static_cast<std::size_t>(p)]; }
  double*& child1(int p) { return child1_[static_cast<std::size_t>(p)]; }
  double*& child2(int p) { return child2_[static_cast<std::size_t>(p)]; }
  double* sbxU(int p) { return sbx_u_.data() + at(p); }
  double* crossed(int p) { return crossed_.data() + at(p); }
  double* coin(int p) { return coin_.data() + at(p); }
  double* v1(int p) { return v1_.data() + at(p); }
  double* v2(int p) { return v2_.data() + at(p); }

  // The kernel on `lanes` = 1, 2 or 4 (4 on CPUs with AVX2: gaWidestLanes()); every width
  // writes the same children bit for bit. Throws ParameterError for another width.
  void breed(int lanes);
  // The same generation as a plain loop, pair by pair and variable by variable, with the scalar
  // operators of sbxVariable and polynomialMutation.
  void breedReference();

 private:
  std::ptrdiff_t at(int p) const { return static_cast<std::ptrdiff_t>(p) * d_; }
  int d_, pairs_;
  double pm_;
  Eigen::VectorXd lb_, ub_, inv_range_;
  EtaPower eta_c_, eta_m_;
  std::vector<double> sbx_u_, crossed_, coin_, v1_, v2_;
  std::vector<const double*> parent1_, parent2_;
  std::vector<double*> child1_, child2_;
  struct Mutation {  // a child's variable drawn for mutation: where it is, its draw, its index
    double* value;
    double v;
    int j;
  };
  std::vector<Mutation> todo_;  // room for every variable of every child
  friend struct GaLanes;
};

// The widest lane count the kernel runs on this CPU: 4 with AVX2, else 2.
int gaWidestLanes();

// A generation from matrices (dim x pairs each, column k = pair k), for tests: `lanes` = 1, 2 or
// 4 runs the kernel, 0 the reference loop. Validates the parameters and the shapes.
void gaBreed(const GaParams& params, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
             const Eigen::MatrixXd& parents1, const Eigen::MatrixXd& parents2, const Eigen::MatrixXd& sbx_u,
             const Eigen::MatrixXd& crossed, const Eigen::MatrixXd& coin, const Eigen::MatrixXd& v1,
             const Eigen::MatrixXd& v2, Eigen::MatrixXd& children1, Eigen::MatrixXd& children2, int lanes);

}  // namespace arcik::detail
