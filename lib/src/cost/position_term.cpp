#include "arcik/cost/position_term.hpp"

#include "arcik/errors.hpp"

namespace arcik {

void checkTarget(const Eigen::Vector3d& target) {
  if (!target.allFinite()) throw ParameterError("target", "must be three finite numbers (mm)");
  if (target.cwiseAbs().maxCoeff() > kMaxTargetMm)
    throw ParameterError("target", "coordinates must be within +-1e9 mm (arcik works in millimetres)");
}

}  // namespace arcik
