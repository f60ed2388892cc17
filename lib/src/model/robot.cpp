#include "arcik/model/robot.hpp"

#include <cmath>
#include <sstream>

#include "arcik/errors.hpp"
#include "arcik/limits.hpp"

namespace arcik {
namespace {

std::string num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string where(std::size_t k) { return "section " + std::to_string(k + 1) + ": "; }

void checkSection(const Section& s, std::size_t k) {
  auto fail = [&](const std::string& what) { throw ModelError(where(k) + what); };
  // Bounded both ways (arcik/limits.hpp): 1e300 mm overflows squared positions, 1e-300 mm the
  // curvature theta / length.
  if (!std::isfinite(s.length) || s.length <= 0.0)
    fail("length must be a finite number > 0 mm (got " + num(s.length) + ")");
  if (s.length < kMinSectionLengthMm || s.length > kMaxMillimetres)
    fail("length must be in [1e-6, 1e9] mm (got " + num(s.length) + ")");
  if (!std::isfinite(s.phi)) fail("phi must be finite");
  if (!std::isfinite(s.theta_min) || !std::isfinite(s.theta_max))
    fail("theta bounds must be finite");
  const auto turn = [](double a) { return std::abs(a) <= kMaxAngleRad; };
  if (!turn(s.phi)) fail("phi must be within +-1e5 rad (got " + num(s.phi) + ")");
  if (!turn(s.theta_min) || !turn(s.theta_max))
    fail("theta bounds must be within +-1e5 rad (got [" + num(s.theta_min) + ", " + num(s.theta_max) + "])");
  if (!(s.theta_min < s.theta_max))
    fail("theta_min must be < theta_max (got " + std::to_string(s.theta_min) + " >= " +
         std::to_string(s.theta_max) + ")");
  if (!std::isfinite(s.radius) || s.radius < 0.0 || s.radius > kMaxMillimetres)
    fail("radius must be a finite number in [0, 1e9] mm (got " + num(s.radius) + ")");
  if (s.phi_free) {
    if (!std::isfinite(s.phi_min) || !std::isfinite(s.phi_max)) fail("phi bounds must be finite");
    if (!turn(s.phi_min) || !turn(s.phi_max))
      fail("phi bounds must be within +-1e5 rad (got [" + num(s.phi_min) + ", " + num(s.phi_max) + "])");
    if (!(s.phi_min < s.phi_max)) fail("phi_min must be < phi_max");
  }
}

}  // namespace

Robot::Robot(std::vector<Section> sections, std::string name)
    : name_(std::move(name)), sections_(std::move(sections)) {
  if (sections_.empty()) throw ModelError("a robot needs at least one section");
  std::vector<double> lo, hi;
  for (std::size_t k = 0; k < sections_.size(); ++k) {
    const Section& s = sections_[k];
    checkSection(s, k);
    theta_index_.push_back(static_cast<int>(lo.size()));
    lo.push_back(s.theta_min);
    hi.push_back(s.theta_max);
    if (s.phi_free) {
      phi_index_.push_back(static_cast<int>(lo.size()));
      lo.push_back(s.phi_min);
      hi.push_back(s.phi_max);
    } else {
      phi_index_.push_back(-1);
    }
    double c = std::cos(s.phi), sn = std::sin(s.phi);
    int turns = -1;
    if (std::abs(sn) <= 1e-15) {
      sn = 0.0;
      c = c > 0.0 ? 1.0 : -1.0;
      turns = c > 0.0 ? 0 : 2;
    } else if (std::abs(c) <= 1e-15) {
      c = 0.0;
      sn = sn > 0.0 ? 1.0 : -1.0;
      turns = sn > 0.0 ? 1 : 3;
    }
    cos_phi_.push_back(c);
    sin_phi_.push_back(sn);
    quarter_turns_.push_back(s.phi_free ? -1 : turns);
    total_length_ += s.length;
  }
  num_variables_ = static_cast<int>(lo.size());
  lower_ = Eigen::Map<Eigen::VectorXd>(lo.data(), num_variables_);
  upper_ = Eigen::Map<Eigen::VectorXd>(hi.data(), num_variables_);
}

bool Robot::withinBounds(const Eigen::VectorXd& q, double slack) const {
  if (q.size() != num_variables_) return false;
  for (int i = 0; i < num_variables_; ++i)
    if (!(q[i] >= lower_[i] - slack && q[i] <= upper_[i] + slack)) return false;
  return true;
}

Eigen::VectorXd Robot::clampToBounds(const Eigen::VectorXd& q) const {
  checkConfiguration(q);
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

Eigen::VectorXd Robot::straightConfiguration() const {
  return Eigen::VectorXd::Zero(num_variables_).cwiseMax(lower_).cwiseMin(upper_);
}

std::vector<std::string> Robot::variableNames() const {
  std::vector<std::string> names(static_cast<std::size_t>(num_variables_));
  for (int k = 0; k < numSections(); ++k) {
    names[static_cast<std::size_t>(thetaIndex(k))] = "theta" + std::to_string(k + 1);
    if (phiIndex(k) >= 0) names[static_cast<std::size_t>(phiIndex(k))] = "phi" + std::to_string(k + 1);
  }
  return names;
}

void Robot::checkConfiguration(const Eigen::VectorXd& q, const char* what) const {
  if (q.size() != num_variables_) {
    std::ostringstream os;
    os << what << " has " << q.size() << " entries; robot '" << name_ << "' has " << num_variables_
       << " variables";
    throw ModelError(os.str());
  }
  if (!q.allFinite()) throw ModelError(std::string(what) + " has a non-finite entry");
}

}  // namespace arcik
