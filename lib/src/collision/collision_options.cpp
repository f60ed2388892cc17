#include "arcik/collision/collision_options.hpp"

#include <cmath>
#include <string>

#include "arcik/errors.hpp"
#include "arcik/limits.hpp"

namespace arcik {

void CollisionOptions::validate() const {
  require(capsules_per_section >= 1 && capsules_per_section <= 1000, "CollisionOptions::capsules_per_section",
          "must be in [1, 1000] (got " + std::to_string(capsules_per_section) + ")");
  // Bounded so that weight * penetration^2 stays finite (arcik/limits.hpp).
  require(std::isfinite(safety_margin) && safety_margin >= 0.0 && safety_margin <= kMaxMillimetres,
          "CollisionOptions::safety_margin", "must be a finite number in [0, 1e9] mm");
  require(std::isfinite(penalty_weight) && penalty_weight >= 0.0 && penalty_weight <= kMaxWeight,
          "CollisionOptions::penalty_weight", "must be a finite number in [0, 1e12]");
}

}  // namespace arcik
