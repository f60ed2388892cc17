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

}  // namespace

void validateSection(const Section& s, int k) {
  auto fail = [&](const char* field, const std::string& what) { throw ModelError(k, field, what); };
  // Bounded both ways (arcik/limits.hpp): 1e300 mm overflows squared positions, 1e-300 mm the
  // curvature theta / length.
  if (!std::isfinite(s.length)) fail("length", "must be a finite number (got " + num(s.length) + ")");
  if (!(s.length > 0.0)) fail("length", "must be > 0 mm (got " + num(s.length) + ")");
  if (s.length < kMinSectionLengthMm) fail("length", "must be >= 1e-6 mm (got " + num(s.length) + ")");
  if (s.length > kMaxMillimetres) fail("length", "must be <= 1e9 mm (got " + num(s.length) + ")");
  if (!std::isfinite(s.radius) || s.radius < 0.0 || s.radius > kMaxMillimetres)
    fail("radius", "must be a finite number in [0, 1e9] mm (got " + num(s.radius) + ")");
  const auto angle = [&](const char* field, double a) {
    if (!std::isfinite(a)) fail(field, "must be a finite number (got " + num(a) + ")");
    if (!(std::abs(a) <= kMaxAngleRad))
      fail(field, num(a) + " is beyond one turn (|angle| <= 2 pi); angles are radians, not degrees");
  };
  angle("phi", s.phi);
  angle("theta_min", s.theta_min);
  angle("theta_max", s.theta_max);
  if (!(s.theta_min < s.theta_max))
    fail("theta_max", "theta_min (" + num(s.theta_min) + ") must be < theta_max (" + num(s.theta_max) + ")");
  if (s.phi_free) {
    if (s.phi != 0.0)
      fail("phi", "has no effect when phi_free is true (phi is then a variable in [phi_min, phi_max])");
    angle("phi_min", s.phi_min);
    angle("phi_max", s.phi_max);
    if (!(s.phi_min < s.phi_max))
      fail("phi_max", "phi_min (" + num(s.phi_min) + ") must be < phi_max (" + num(s.phi_max) + ")");
  } else {
    const Section defaults;
    if (s.phi_min != defaults.phi_min) fail("phi_min", "has no effect unless phi_free is true");
    if (s.phi_max != defaults.phi_max) fail("phi_max", "has no effect unless phi_free is true");
  }
}

const char* rotationConventionName(RotationConvention c) {
  return c == RotationConvention::paper ? "paper" : "webster_jones";
}

std::vector<std::string> rotationConventionNames() { return {"webster_jones", "paper"}; }

RotationConvention rotationConventionFromName(const std::string& name) {
  if (name == "webster_jones") return RotationConvention::webster_jones;
  if (name == "paper") return RotationConvention::paper;
  throw ModelError("unknown rotation convention '" + name + "' (webster_jones or paper)");
}

Robot::Robot(std::vector<Section> sections, std::string name, RotationConvention rotation)
    : name_(std::move(name)), rotation_(rotation), sections_(std::move(sections)) {
  if (sections_.empty()) throw ModelError("a robot needs at least one section");
  if (rotation_ != RotationConvention::webster_jones && rotation_ != RotationConvention::paper)
    throw ModelError("rotation: not a RotationConvention");
  std::vector<double> lo, hi;
  for (std::size_t k = 0; k < sections_.size(); ++k) {
    const Section& s = sections_[k];
    validateSection(s, static_cast<int>(k));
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
