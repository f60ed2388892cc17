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
  const auto length = [&](const char* field, double l) {
    if (!std::isfinite(l)) fail(field, "must be a finite number (got " + num(l) + ")");
    if (!(l > 0.0)) fail(field, "must be > 0 mm (got " + num(l) + ")");
    if (l < kMinSectionLengthMm) fail(field, "must be >= 1e-6 mm (got " + num(l) + ")");
    if (l > kMaxMillimetres) fail(field, "must be <= 1e9 mm (got " + num(l) + ")");
  };
  length("length", s.length);
  if (s.length_free) {
    length("length_min", s.length_min);
    length("length_max", s.length_max);
    if (!(s.length_min < s.length_max))
      fail("length_max", "length_min (" + num(s.length_min) + ") must be < length_max (" + num(s.length_max) + ")");
    if (!(s.length >= s.length_min && s.length <= s.length_max))
      fail("length", "the home length of an extensible section (" + num(s.length) + ") must lie in [length_min, length_max] = [" +
                         num(s.length_min) + ", " + num(s.length_max) + "]");
  } else {
    if (s.length_min != 0.0) fail("length_min", "has no effect unless length_free is true");
    if (s.length_max != 0.0) fail("length_max", "has no effect unless length_free is true");
  }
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

// Tendons obey the same kind of rules as sections (model/tendon.hpp).
void validateTendon(const Tendon& t, int index, int num_sections) {
  const auto fail = [&](const char* field, const std::string& what) {
    throw ModelError("tendons[" + std::to_string(index) + "]." + field + ": " + what);
  };
  if (t.section < 0 || t.section >= num_sections)
    fail("section", std::to_string(t.section) + " is not a section of this robot (0-based, 0.." +
                        std::to_string(num_sections - 1) + ")");
  if (!(std::isfinite(t.radius) && t.radius > 0.0 && t.radius <= kMaxMillimetres))
    fail("radius", "must be a finite number in (0, 1e9] mm (got " + num(t.radius) + ")");
  if (!std::isfinite(t.angle)) fail("angle", "must be a finite number (got " + num(t.angle) + ")");
  if (!(std::abs(t.angle) <= kMaxAngleRad))
    fail("angle", num(t.angle) + " is beyond one turn (|angle| <= 2 pi); angles are radians, not degrees");
  if (!(t.displacement_limit >= 0.0))
    fail("displacement_limit", "must be >= 0 mm (got " + num(t.displacement_limit) + ")");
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

Robot::Robot(std::vector<Section> sections, std::string name, RotationConvention rotation,
             const Eigen::Isometry3d& base, std::vector<Tendon> tendons)
    : name_(std::move(name)), rotation_(rotation), sections_(std::move(sections)), base_(base),
      tendons_(std::move(tendons)) {
  if (sections_.empty()) throw ModelError("a robot needs at least one section");
  if (rotation_ != RotationConvention::webster_jones && rotation_ != RotationConvention::paper)
    throw ModelError("rotation: not a RotationConvention");
  const Eigen::Matrix3d r = base_.linear();
  if (!base_.matrix().allFinite()) throw ModelError("base: the pose has a non-finite entry");
  if (!(base_.translation().cwiseAbs().maxCoeff() <= kMaxMillimetres))
    throw ModelError("base: the position must lie within +-1e9 mm");
  if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-9 && r.determinant() > 0.0))
    throw ModelError("base: the rotation is not a rotation matrix (orthonormal within 1e-9, determinant +1)");
  if (base_.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1)) throw ModelError("base: not an affine transform");
  has_base_ = !base_.matrix().isIdentity(0.0);
  std::vector<double> lo, hi;
  for (std::size_t k = 0; k < sections_.size(); ++k) {
    const Section& s = sections_[k];
    validateSection(s, static_cast<int>(k));
    theta_index_.push_back(static_cast<int>(lo.size()));
    lo.push_back(s.theta_min);
    hi.push_back(s.theta_max);
    periodic_.push_back(0);
    if (s.phi_free) {
      phi_index_.push_back(static_cast<int>(lo.size()));
      lo.push_back(s.phi_min);
      hi.push_back(s.phi_max);
      periodic_.push_back(s.phi_max - s.phi_min >= 2.0 * kPi ? 1 : 0);
    } else {
      phi_index_.push_back(-1);
    }
    if (s.length_free) {
      length_index_.push_back(static_cast<int>(lo.size()));
      lo.push_back(s.length_min);
      hi.push_back(s.length_max);
      periodic_.push_back(0);
      has_extensible_ = true;
    } else {
      length_index_.push_back(-1);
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
    total_length_ += s.longest();
  }
  for (std::size_t i = 0; i < tendons_.size(); ++i) {
    validateTendon(tendons_[i], static_cast<int>(i), numSections());
    has_tendon_limits_ |= tendons_[i].hasLimit();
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
  Eigen::VectorXd q = Eigen::VectorXd::Zero(num_variables_).cwiseMax(lower_).cwiseMin(upper_);
  for (int k = 0; k < numSections(); ++k)
    if (const int i = lengthIndex(k); i >= 0) q[i] = section(k).length;
  return q;
}

double Robot::totalLength(const Eigen::VectorXd& q) const {
  if (!has_extensible_) return total_length_;
  checkConfiguration(q);
  double sum = 0.0;
  for (int k = 0; k < numSections(); ++k) sum += length(q, k);
  return sum;
}

std::vector<std::string> Robot::variableNames() const {
  std::vector<std::string> names(static_cast<std::size_t>(num_variables_));
  for (int k = 0; k < numSections(); ++k) {
    names[static_cast<std::size_t>(thetaIndex(k))] = "theta" + std::to_string(k + 1);
    if (phiIndex(k) >= 0) names[static_cast<std::size_t>(phiIndex(k))] = "phi" + std::to_string(k + 1);
    if (lengthIndex(k) >= 0) names[static_cast<std::size_t>(lengthIndex(k))] = "length" + std::to_string(k + 1);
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
