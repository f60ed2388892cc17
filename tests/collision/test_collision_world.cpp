#include <catch2/catch.hpp>
#include <cmath>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include "arcik/collision/collision_options.hpp"
#include "arcik/collision/collision_world.hpp"
#include "arcik/errors.hpp"
#include "collision/collision_test_util.hpp"

using namespace arcik;
using namespace arcik::testing;

namespace {

// Throws ParameterError naming `field`.
template <class F>
void requireField(F&& f, const std::string& field) {
  try {
    f();
    FAIL("no ParameterError for " << field);
  } catch (const ParameterError& e) {
    CHECK(e.field() == field);
  }
}

// Signed distance from point p to an axis-aligned box of half extents h at the origin.
double pointBoxSigned(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Signed distance from p to a z-aligned cylinder of radius r and half length hl at the origin.
double pointCylinderSigned(const Eigen::Vector3d& p, double r, double hl) {
  const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - r, std::abs(p.z()) - hl);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// FCL's signed distance (libccd GJK/EPA) between a robot capsule and a sphere or capsule
// obstacle: an independent cross-check of the closed forms. Only for pairs at least 1e-3 mm
// from touching: libccd's GJK aborts the process on touching pairs (docs/collision.md), which
// is why the library never calls it. A zero-length robot capsule goes to FCL as a sphere.
PairDistance fclDistance(const Capsule& c, const Obstacle& o) {
  const Eigen::Vector3d d = c.b - c.a;
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  if (d.norm() > 0.0) tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
  tf.translation() = 0.5 * (c.a + c.b);
  const fcl::Capsuled capsule(c.radius, d.norm());
  const fcl::Sphered ball(c.radius);
  const fcl::CollisionGeometryd* robot = d.norm() > 0.0 ? static_cast<const fcl::CollisionGeometryd*>(&capsule) : &ball;
  std::shared_ptr<fcl::CollisionGeometryd> other;
  if (o.type == ShapeType::Sphere) other = std::make_shared<fcl::Sphered>(o.radius);
  if (o.type == ShapeType::Capsule) other = std::make_shared<fcl::Capsuled>(o.radius, o.length);
  REQUIRE(other);
  fcl::DistanceRequestd request(true, true);  // nearest points, signed distance (GJK / EPA)
  fcl::DistanceResultd result;
  fcl::distance(robot, tf, other.get(), fcl::Transform3d(o.pose.matrix()), request, result);
  PairDistance out;
  out.distance = result.min_distance;
  out.on_robot = result.nearest_points[0];
  out.on_other = result.nearest_points[1];
  return out;
}

}  // namespace

TEST_CASE("obstacle and option validation names the field", "[collision]") {
  const auto pose = Eigen::Isometry3d::Identity();
  requireField([] { Obstacle::sphere(Eigen::Vector3d::Zero(), 0.0).validate(); }, "Obstacle::radius");
  requireField([] { Obstacle::sphere(Eigen::Vector3d::Zero(), std::nan("")).validate(); }, "Obstacle::radius");
  requireField([&] { Obstacle::box(pose, Eigen::Vector3d(1, -1, 1)).validate(); }, "Obstacle::size");
  requireField([&] { Obstacle::cylinder(pose, 1.0, 0.0).validate(); }, "Obstacle::length");
  requireField([&] { Obstacle::cylinder(pose, -1.0, 2.0).validate(); }, "Obstacle::radius");
  requireField([&] { Obstacle::capsule(pose, 1.0, -2.0).validate(); }, "Obstacle::length");
  CHECK_NOTHROW(Obstacle::capsule(pose, 1.0, 0.0).validate());
  requireField([&] { Obstacle::fromMesh(pose, nullptr).validate(); }, "Obstacle::mesh");
  requireField([&] { Obstacle::fromMesh(pose, std::make_shared<TriangleMesh>()).validate(); }, "Obstacle::mesh");
  auto bad = cubeMesh(Eigen::Vector3d::Ones());
  bad->triangles[3] = Eigen::Vector3i(0, 1, 8);
  requireField([&] { Obstacle::fromMesh(pose, bad).validate(); }, "Obstacle::mesh");
  Eigen::Isometry3d skew = pose;
  skew.linear()(0, 1) = 0.5;
  requireField([&] { Obstacle::box(skew, Eigen::Vector3d::Ones()).validate(); }, "Obstacle::pose");
  Eigen::Isometry3d mirror = pose;
  mirror.linear()(2, 2) = -1;
  requireField([&] { Obstacle::box(mirror, Eigen::Vector3d::Ones()).validate(); }, "Obstacle::pose");
  // The world names the offending obstacle.
  try {
    CollisionWorld w({Obstacle::sphere(Eigen::Vector3d::Zero(), 1.0), Obstacle::sphere(Eigen::Vector3d::Zero(), -1.0)});
    FAIL("no throw");
  } catch (const ParameterError& e) {
    CHECK(e.field() == "Obstacle::radius");
    CHECK(std::string(e.what()).find("obstacles[1]") != std::string::npos);
  }

  CollisionOptions o;
  CHECK_NOTHROW(o.validate());
  o.capsules_per_section = 0;
  requireField([&] { o.validate(); }, "CollisionOptions::capsules_per_section");
  o = CollisionOptions{};
  o.safety_margin = -1;
  requireField([&] { o.validate(); }, "CollisionOptions::safety_margin");
  o = CollisionOptions{};
  o.penalty_weight = std::numeric_limits<double>::infinity();
  requireField([&] { o.validate(); }, "CollisionOptions::penalty_weight");
}

TEST_CASE("rotationFromRpy is Rz(yaw) Ry(pitch) Rx(roll)", "[collision]") {
  const double r = 0.3, p = -0.7, y = 2.1;
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
  rz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
  CHECK((rotationFromRpy(Eigen::Vector3d(r, p, y)) - rz * ry * rx).norm() < 1e-14);
  CHECK(std::string(toString(ShapeType::Cylinder)) == "cylinder");
}

TEST_CASE("closed-form and FCL distances match analytic sphere and capsule distances", "[collision]") {
  // Robot capsule: axis from (0,0,0) to (0,0,10), radius 1.
  const Capsule cap = makeCapsule(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 10), 1.0);
  const Capsule ball = makeCapsule(Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(0, 0, 5), 1.5);  // a sphere
  for (double x : {10.0, 3.5, 3.0, 2.0, 0.5}) {
    const CollisionWorld w({Obstacle::sphere(Eigen::Vector3d(x, 0, 5), 2.0),
                            Obstacle::sphere(Eigen::Vector3d(x, 0, 14), 2.0),  // beyond the cap: |(x, 0, 4)|
                            Obstacle::capsule(at(Eigen::Vector3d(x, 0, 5), Eigen::Vector3d(kPi / 2, 0, 0)), 2.0, 6.0),
                            Obstacle::capsule(at(Eigen::Vector3d(x, 0, 5)), 2.0, 4.0)});
    const double side = x - 3.0;                          // lateral sphere / crossing capsule / parallel
    const double end = std::hypot(x, 4.0) - 3.0;          // beyond the segment's end
    const double sphere_sphere = x - 3.5;                 // ball (radius 1.5) vs sphere (radius 2)
    INFO("x = " << x);
    const double expected[4] = {side, end, side, side};
    for (int i = 0; i < 4; ++i) {
      INFO("obstacle " << i);
      const PairDistance fast = w.distance(cap, i);
      CHECK(fast.distance == Approx(expected[i]).margin(1e-12));
      CHECK(w.intersects(cap, i) == (expected[i] <= 0));
      // FCL's libccd GJK (separated) and EPA (penetrating) converge to a tolerance. Not at
      // exact contact: there libccd's GJK aborts the process (a failed assertion, see
      // docs/collision.md), which is why arcik does not use it for primitives.
      if (std::abs(expected[i]) < 1e-3) continue;
      const PairDistance fcl = fclDistance(cap, w.obstacles()[static_cast<std::size_t>(i)]);
      CHECK(fcl.distance == Approx(expected[i]).margin(expected[i] > 0 ? 1e-6 : 1e-3));
      if (expected[i] > 0) {
        CHECK((fast.on_robot - fast.on_other).norm() == Approx(expected[i]).margin(1e-9));
        // GJK's nearest points converge more slowly than its distance.
        CHECK((fcl.on_robot - fast.on_robot).norm() < 1e-2);
        CHECK((fcl.on_other - fast.on_other).norm() < 1e-2);
      }
    }
    CHECK(w.distance(ball, 0).distance == Approx(sphere_sphere).margin(1e-12));
    if (std::abs(sphere_sphere) > 1e-3)
      CHECK(fclDistance(ball, w.obstacles()[0]).distance == Approx(sphere_sphere).margin(sphere_sphere > 0 ? 1e-6 : 1e-3));
  }
}

TEST_CASE("box, cylinder and mesh distances are sane", "[collision]") {
  const Eigen::Vector3d size(20, 30, 40), rpy(0.3, -0.5, 1.2);
  const Eigen::Isometry3d pose = at(Eigen::Vector3d(5, -3, 7), rpy);
  const CollisionWorld w({Obstacle::box(pose, size), Obstacle::cylinder(pose, 8.0, 30.0),
                          Obstacle::fromMesh(pose, cubeMesh(size))});
  Rng rng(7);
  int penetrating = 0;
  for (int k = 0; k < 200; ++k) {
    // Every 5th sample lies just outside a face (half its radius away, its stick parallel to the
    // face), so the case of a capsule that penetrates while its axis stays outside is always
    // exercised: random points fall in that thin band around the surface only by luck (five or
    // fewer of 200 for 12 % of seeds).
    const double r = rng.uniform(0.5, 4);
    Eigen::Vector3d p, offset;
    if (k % 5 == 0) {
      const int normal = rng.index(3), along = (normal + 1) % 3;
      Eigen::Vector3d on_face, tangent = Eigen::Vector3d::Zero();
      for (int i = 0; i < 3; ++i) on_face[i] = rng.uniform(-0.5 * size[i] + 6.0, 0.5 * size[i] - 6.0);
      on_face[normal] = (rng.uniform() < 0.5 ? -1.0 : 1.0) * (0.5 * size[normal] + 0.5 * r);
      tangent[along] = rng.uniform(-3.0, 3.0);
      p = pose * on_face;
      offset = pose.linear() * tangent;
    } else {
      p = pose * randomPoint(rng, -35, 35);
      offset = randomPoint(rng, -6, 6);
    }
    const Capsule ball = makeCapsule(p, p, r);
    const Eigen::Vector3d local = pose.inverse() * p;
    const double box = pointBoxSigned(local, 0.5 * size) - r;
    const double cyl = pointCylinderSigned(local, 8.0, 15.0) - r;
    INFO("point " << local.transpose() << " r " << r);
    // Penetration depth by EPA: within its tolerance when the deepest direction is unique.
    CHECK(w.distance(ball, 0).distance == Approx(box).margin(box > 0 ? 1e-6 : 1e-2));
    CHECK(w.intersects(ball, 0) == (box <= 0));
    CHECK(w.distance(ball, 1).distance == Approx(cyl).margin(cyl > 0 ? 1e-6 : 1e-2));
    CHECK(w.intersects(ball, 1) == (cyl <= 0));
    // The mesh cube is the box's surface. A capsule whose axis stays outside the box gets the
    // box's clearance, positive or penetrating (R - axis distance); once its axis reaches the
    // surface the estimate saturates at -R.
    // A sphere (capsule of length 0) whose centre is outside: mesh and box agree, also when
    // the sphere cuts the surface.
    if (pointBoxSigned(local, 0.5 * size) > 1e-9) CHECK(w.distance(ball, 2).distance == Approx(box).margin(1e-6));
    const Capsule stick = makeCapsule(p, p + offset, r);
    const Capsule stick_axis = makeCapsule(stick.a, stick.b, 0.0);
    const double box_stick = w.distance(stick, 0).distance, axis = w.distance(stick_axis, 0).distance;
    const PairDistance mesh = w.distance(stick, 2);
    if (axis > 1e-9) {
      CHECK(mesh.distance == Approx(box_stick).margin(1e-6));
      CHECK(std::abs(pointBoxSigned(pose.inverse() * mesh.on_other, 0.5 * size)) < 1e-6);
      if (box_stick > 0) CHECK((mesh.on_robot - mesh.on_other).norm() == Approx(box_stick).margin(1e-6));
      penetrating += box_stick < 0;
    } else {
      const double sa = pointBoxSigned(pose.inverse() * stick.a, 0.5 * size);
      const double sb = pointBoxSigned(pose.inverse() * stick.b, 0.5 * size);
      if (std::max(sa, sb) >= 0)
        CHECK(mesh.distance == Approx(-r).margin(1e-6));  // the axis crosses the surface
      else  // the axis is inside: its distance to the surface is attained at an end (convexity)
        CHECK(mesh.distance == Approx(-std::max(sa, sb) - r).margin(1e-6));
    }
    CHECK(w.intersects(stick, 2) == (mesh.distance <= 0));
    // Nearest points of the box: on the box surface, at the reported distance.
    const PairDistance b = w.distance(ball, 0);
    if (box > 0) {
      CHECK(std::abs(pointBoxSigned(pose.inverse() * b.on_other, 0.5 * size)) < 1e-6);
      CHECK((b.on_robot - b.on_other).norm() == Approx(box).margin(1e-6));
    }
  }
  CHECK(penetrating >= 40);  // the 40 samples built next to a face, and any random ones
}

TEST_CASE("broad phase gives the brute-force results on a 200-obstacle world", "[collision]") {
  Rng rng(11);
  auto obstacles = randomObstacles(200, rng);
  obstacles.push_back(Obstacle::fromMesh(at(Eigen::Vector3d(30, 40, 150), Eigen::Vector3d(0.2, 0.1, 0.4)),
                                         cubeMesh(Eigen::Vector3d(30, 20, 10))));
  const CollisionWorld w(obstacles);
  CHECK(w.broadPhase().depth() <= 8);
  int hits = 0;
  for (int k = 0; k < 300; ++k) {
    // Every 10th capsule starts at an obstacle's centre, so hits are certain to be compared
    // (random capsules hit 3 or fewer of 300 for 18 % of seeds).
    const auto pick = static_cast<std::size_t>(rng.index(static_cast<int>(obstacles.size())));
    const Eigen::Vector3d a = k % 10 == 0 ? obstacles[pick].pose.translation() : randomPoint(rng, -200, 300);
    const Capsule c = makeCapsule(a, a + randomPoint(rng, -20, 20), rng.uniform(0, 8));
    double brute = kInfinity;
    int brute_i = -1;
    bool brute_hit = false;
    std::vector<int> brute_overlaps;
    for (int i = 0; i < w.size(); ++i) {
      const double d = w.distance(c, i).distance;
      if (d < brute) {
        brute = d;
        brute_i = i;
      }
      brute_hit = brute_hit || w.intersects(c, i);
      if (aabbOverlap(w.bounds(i), capsuleBounds(c))) brute_overlaps.push_back(i);
    }
    int got_i = -2;
    const PairDistance got = w.nearest(c, kInfinity, &got_i);
    CHECK(got.distance == brute);
    CHECK(got_i == brute_i);
    CHECK(w.inCollision(c) == brute_hit);
    hits += brute_hit;
    std::vector<int> overlaps;
    w.broadPhase().visitOverlaps(capsuleBounds(c), [&](int i) {
      overlaps.push_back(i);
      return true;
    });
    std::sort(overlaps.begin(), overlaps.end());
    CHECK(overlaps == brute_overlaps);
    // A cutoff: exact below it, infinity when nothing is within it.
    const double cutoff = 10.0;
    const PairDistance cut = w.nearest(c, cutoff);
    CHECK(cut.distance == (brute < cutoff ? brute : kInfinity));
  }
  CHECK(hits >= 20);
  CHECK(hits < 297);
}
