#include "arcik/planning/space_information.hpp"

#include <algorithm>
#include <cmath>

#include "arcik/errors.hpp"
#include "arcik/limits.hpp"
#include "arcik/planning/state_space.hpp"
#include "arcik/planning/validity_checker.hpp"

namespace arcik {
namespace ob = ompl::base;

ob::SpaceInformationPtr makeSpaceInformation(std::shared_ptr<const CollisionChecker> checker,
                                             double motion_tolerance_mm, const std::atomic<bool>* stop) {
  if (!checker) throw ParameterError("checker", "must not be null");
  require(std::isfinite(motion_tolerance_mm) && motion_tolerance_mm >= kMinMotionToleranceMm &&
              motion_tolerance_mm <= kMaxMillimetres,
          "motion_tolerance_mm", "must be in [1e-6, 1e9] mm");
  auto si = std::make_shared<ob::SpaceInformation>(makeStateSpace(checker->robot()));
  si->setStateValidityChecker(std::make_shared<CollisionValidityChecker>(si, checker, motion_tolerance_mm));
  const double step = motionStep(checker->robot(), motion_tolerance_mm);
  si->setMotionValidator(std::make_shared<TubeMotionValidator>(si, step, stop));
  // OMPL's own interpolation checks (e.g. in the path simplifier) use this fraction.
  si->setStateValidityCheckingResolution(std::min(0.5, step / si->getMaximumExtent()));
  si->setup();
  return si;
}

}  // namespace arcik
