#include "arcik/cost/closeness_term.hpp"

#include <cmath>

#include "arcik/errors.hpp"
#include "arcik/limits.hpp"

namespace arcik {

ClosenessTerm::ClosenessTerm(Eigen::VectorXd seed, double weight)
    : seed_(std::move(seed)), weight_(weight), sqrt_weight_(std::sqrt(weight)) {
  require(std::isfinite(weight) && weight > 0.0 && weight <= kMaxWeight, "ClosenessTerm::weight",
          "must be a finite number in (0, 1e12]");
  require(seed_.size() > 0 && seed_.allFinite(), "ClosenessTerm::seed", "must be a non-empty finite configuration");
}

void ClosenessTerm::residuals(const Eigen::VectorXd& q, const Eigen::Vector3d&, Eigen::Ref<Eigen::VectorXd> out) const {
  if (q.size() != seed_.size())
    throw ParameterError("ClosenessTerm::seed", "has " + std::to_string(seed_.size()) +
                                                    " entries; the configuration has " + std::to_string(q.size()));
  out = sqrt_weight_ * (q - seed_);
}

}  // namespace arcik
