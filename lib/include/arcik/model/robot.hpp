#pragma once
// An immutable multi-section constant-curvature robot. Configurations are Eigen vectors with
// one entry per variable: for each section its bending angle theta, followed by its phi when
// that section's bending plane is free, followed by its length when the section is extensible.
// The robot stands at its base pose in the world: every position, frame and Jacobian the
// kinematics return is in the world frame. Shared read-only between threads.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "arcik/model/section.hpp"
#include "arcik/model/tendon.hpp"

namespace arcik {

// The rotation R_k of a section's end frame relative to its base frame; the end position is the
// same in both (paper Eq. 13, Webster & Jones 2010 Eq. 1).
//   webster_jones: R_k = Rz(phi) Ry(theta) Rz(-phi), a rotation by theta about (-sin phi, cos phi,
//     0): the frame's z axis is the backbone's tangent (tangent-continuous arcs; the default).
//   paper: the literal rot(u_k, theta) of Djedili et al. Eq. 13-14, u = (sin phi, cos phi, 0)
//     (y for phi = 0, x for phi = pi/2), i.e. Rz(-phi) Ry(theta) Rz(phi). It equals webster_jones
//     for phi = 0 and pi; otherwise the end frame's z axis leaves the tangent (a kink at the joint).
enum class RotationConvention { webster_jones, paper };

// Names as in scene files ("webster_jones", "paper"); fromName throws ModelError for others.
const char* rotationConventionName(RotationConvention c);
std::vector<std::string> rotationConventionNames();
RotationConvention rotationConventionFromName(const std::string& name);

// Thread safety: immutable after construction; const members may be called from any number of threads.
class Robot {
 public:
  // Throws ModelError when the sections do not describe a valid robot (validateSection) or
  // the base is not a rigid transform (a rotation within 1e-9 of orthonormal with det +1, a
  // finite translation within +-1e9 mm), or a tendon breaks validateTendon.
  explicit Robot(std::vector<Section> sections, std::string name = "robot",
                 RotationConvention rotation = RotationConvention::webster_jones,
                 const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity(), std::vector<Tendon> tendons = {});

  const std::string& name() const { return name_; }
  RotationConvention rotation() const { return rotation_; }
  const std::vector<Section>& sections() const { return sections_; }
  const Section& section(int k) const { return sections_[static_cast<std::size_t>(k)]; }
  int numSections() const { return static_cast<int>(sections_.size()); }
  int numVariables() const { return num_variables_; }
  // The longest the backbone can be, mm: the sum of the fixed lengths and of the length_max of
  // the extensible sections.
  double totalLength() const { return total_length_; }
  // The backbone's length in configuration q.
  double totalLength(const Eigen::VectorXd& q) const;
  bool hasExtensibleSections() const { return has_extensible_; }

  // World pose of the robot's base frame (the first section starts at its origin along its z).
  const Eigen::Isometry3d& base() const { return base_; }
  // False when base() is exactly the identity: the kinematics then skip the transform.
  bool hasBase() const { return has_base_; }

  // The tendons (cable space, tendon.hpp); empty for a robot described without them.
  const std::vector<Tendon>& tendons() const { return tendons_; }
  bool hasTendonLimits() const { return has_tendon_limits_; }

  const Eigen::VectorXd& lowerBounds() const { return lower_; }
  const Eigen::VectorXd& upperBounds() const { return upper_; }
  bool withinBounds(const Eigen::VectorXd& q, double slack = 0.0) const;
  Eigen::VectorXd clampToBounds(const Eigen::VectorXd& q) const;

  // Index of section k's theta (and phi, or -1 when phi is fixed; and length, or -1 when the
  // length is fixed) in a configuration vector.
  int thetaIndex(int k) const { return theta_index_[static_cast<std::size_t>(k)]; }
  int phiIndex(int k) const { return phi_index_[static_cast<std::size_t>(k)]; }
  int lengthIndex(int k) const { return length_index_[static_cast<std::size_t>(k)]; }
  // Per variable: 1 for a free bending plane spanning a full turn (phi_max - phi_min >= 2 pi),
  // whose two bounds are one plane, so searches wrap around it instead of stopping at it.
  const std::vector<char>& periodicVariables() const { return periodic_; }

  // Bending angle and plane of section k in configuration q.
  double theta(const Eigen::VectorXd& q, int k) const { return q[thetaIndex(k)]; }
  double phi(const Eigen::VectorXd& q, int k) const {
    const int i = phiIndex(k);
    return i < 0 ? section(k).phi : q[i];
  }
  // Arc length of section k in configuration q.
  double length(const Eigen::VectorXd& q, int k) const {
    const int i = lengthIndex(k);
    return i < 0 ? section(k).length : q[i];
  }

  // The straight robot: theta 0, phi variables at the clamped value 0, lengths at their home
  // value Section::length.
  Eigen::VectorXd straightConfiguration() const;
  // Short names of the variables ("theta1", "phi2", "length3", ...), for reports and files.
  std::vector<std::string> variableNames() const;
  // Throws ModelError unless q has numVariables() finite entries.
  void checkConfiguration(const Eigen::VectorXd& q, const char* what = "configuration") const;

  // Precomputed cos/sin of fixed bending planes: the FK hot loop reads these. A plane within
  // 1e-15 rad of a multiple of pi/2 gets exactly 0 and +-1 (the double nearest pi/2 has cosine
  // 6.1e-17, which would tilt the plane by that much: below 1e-14 mm at the tip).
  double cosPhi(int k) const { return cos_phi_[static_cast<std::size_t>(k)]; }
  double sinPhi(int k) const { return sin_phi_[static_cast<std::size_t>(k)]; }
  // Section k's fixed bending plane as quarter turns (0..3: phi = 0, pi/2, pi, 3 pi/2 mod 2 pi,
  // within 1e-15 rad), or -1 for a free or oblique plane. The FK rotates such planes by
  // permuting coordinates instead of multiplying.
  int quarterTurns(int k) const { return quarter_turns_[static_cast<std::size_t>(k)]; }

 private:
  std::string name_;
  RotationConvention rotation_ = RotationConvention::webster_jones;
  std::vector<Section> sections_;
  std::vector<int> theta_index_, phi_index_, length_index_, quarter_turns_;
  std::vector<char> periodic_;
  std::vector<double> cos_phi_, sin_phi_;
  Eigen::VectorXd lower_, upper_;
  Eigen::Isometry3d base_ = Eigen::Isometry3d::Identity();
  bool has_base_ = false;
  std::vector<Tendon> tendons_;
  bool has_tendon_limits_ = false;
  bool has_extensible_ = false;
  int num_variables_ = 0;
  double total_length_ = 0.0;
};

}  // namespace arcik
