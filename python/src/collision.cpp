// Collision: obstacles (every shape; meshes from STL files or numpy vertex / face arrays), the
// world, the checker (collision, clearance, closest points), the penalty term and
// collision-aware solving.

#include "arcik/collision/collision_world.hpp"
#include "arcik/collision/obstacle.hpp"
#include "arcik/cost/collision_penalty.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "common.hpp"
#include "ik_bindings.hpp"

namespace arcik::python {

using namespace pybind11::literals;

namespace {

Obstacle named(Obstacle o, const std::string& name) {
  o.name = name;
  o.validate();
  return o;
}

std::shared_ptr<TriangleMesh> meshArg(const py::object& vertices, const py::object& faces) {
  auto mesh = std::make_shared<TriangleMesh>();
  const Eigen::MatrixXd v = matrixArg(vertices, "vertices", -1, 3);
  const Eigen::MatrixXd f = matrixArg(faces, "faces", -1, 3);
  for (Eigen::Index i = 0; i < v.rows(); ++i) mesh->vertices.emplace_back(v.row(i).transpose());
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    Eigen::Vector3i t;
    for (int j = 0; j < 3; ++j) {
      const double x = f(i, j);
      if (x != std::floor(x) || x < 0 || x >= static_cast<double>(v.rows()))
        throw py::value_error("faces[" + std::to_string(i) + ", " + std::to_string(j) + "]: must be a vertex index in 0.." +
                              std::to_string(v.rows() - 1) + " (got " + number(x) + ")");
      t[j] = static_cast<int>(x);
    }
    mesh->triangles.push_back(t);
  }
  return mesh;
}

}  // namespace

void bindCollision(py::module_& m) {
  py::class_<Obstacle>(m, "Obstacle",
                       "An obstacle: sphere, box, cylinder, capsule or triangle mesh, with a pose (4x4 or a position). "
                       "Build with Obstacle.sphere / box / cylinder / capsule / mesh / from_stl.")
      .def_static("sphere", [](const py::object& c, double r, const std::string& name) {
                    return named(Obstacle::sphere(vector3Arg(c, "center"), r), name);
                  }, "center"_a, "radius"_a, "name"_a = "")
      .def_static("box", [](const py::object& pose, const py::object& size, const std::string& name) {
                    return named(Obstacle::box(poseArg(pose, "pose"), vector3Arg(size, "size")), name);
                  }, "pose"_a, "size"_a, "name"_a = "", "size: the full edge lengths (3,), mm")
      .def_static("cylinder", [](const py::object& pose, double r, double l, const std::string& name) {
                    return named(Obstacle::cylinder(poseArg(pose, "pose"), r, l), name);
                  }, "pose"_a, "radius"_a, "length"_a, "name"_a = "", "along the local z axis")
      .def_static("capsule", [](const py::object& pose, double r, double l, const std::string& name) {
                    return named(Obstacle::capsule(poseArg(pose, "pose"), r, l), name);
                  }, "pose"_a, "radius"_a, "length"_a, "name"_a = "")
      .def_static("mesh", [](const py::object& pose, const py::object& vertices, const py::object& faces, const std::string& name) {
                    return named(Obstacle::fromMesh(poseArg(pose, "pose"), meshArg(vertices, faces)), name);
                  }, "pose"_a, "vertices"_a, "faces"_a, "name"_a = "",
                  "vertices (V, 3) mm, faces (F, 3) vertex indices (any integer or float dtype)")
      .def_static("from_stl", [](const std::string& path, const py::object& pose, double scale, const std::string& name) {
                    return named(Obstacle::fromMesh(poseArg(pose, "pose"), std::make_shared<TriangleMesh>(readStl(path, scale))), name);
                  }, "path"_a, "pose"_a = py::none(), "scale"_a = 1.0, "name"_a = "")
      .def_property_readonly("type", [](const Obstacle& o) { return toString(o.type); })
      .def_readonly("name", &Obstacle::name)
      .def_property_readonly("pose", [](const Obstacle& o) { return toArray(o.pose); })
      .def_readonly("radius", &Obstacle::radius)
      .def_readonly("length", &Obstacle::length)
      .def_property_readonly("size", [](const Obstacle& o) { return toArray(Eigen::VectorXd(o.size)); })
      .def_property_readonly("vertices", [](const Obstacle& o) {
        return o.mesh ? py::object(pointsArray(o.mesh->vertices)) : py::object(py::none());
      })
      .def_property_readonly("faces", [](const Obstacle& o) -> py::object {
        if (!o.mesh) return py::none();
        py::array_t<int> a({static_cast<py::ssize_t>(o.mesh->triangles.size()), py::ssize_t(3)});
        int* out = a.mutable_data();
        for (const auto& t : o.mesh->triangles) out = std::copy(t.data(), t.data() + 3, out);
        return a;
      })
      .def("__repr__", [](const Obstacle& o) {
        const auto p = o.pose.translation();
        return std::string("<arcik.Obstacle ") + toString(o.type) + (o.name.empty() ? "" : " '" + o.name + "'") + " at (" +
               number(p.x()) + ", " + number(p.y()) + ", " + number(p.z()) + ")>";
      });
  m.def("read_stl", [](const std::string& path, double scale) {
          const TriangleMesh mesh = readStl(path, scale);
          py::array_t<int> faces({static_cast<py::ssize_t>(mesh.triangles.size()), py::ssize_t(3)});
          int* out = faces.mutable_data();
          for (const auto& t : mesh.triangles) out = std::copy(t.data(), t.data() + 3, out);
          return py::make_tuple(pointsArray(mesh.vertices), faces);
        }, "path"_a, "scale"_a = 1.0, "An STL file (ASCII or binary) as (vertices (V, 3), faces (F, 3)).");

  py::class_<CollisionWorld, std::shared_ptr<CollisionWorld>>(m, "CollisionWorld", "Obstacles, immutable; shared between threads.")
      .def(py::init([](std::vector<Obstacle> obstacles) { return std::make_shared<CollisionWorld>(std::move(obstacles)); }),
           "obstacles"_a = std::vector<Obstacle>{})
      .def_property_readonly("obstacles", &CollisionWorld::obstacles)
      .def("__len__", &CollisionWorld::size)
      .def("__repr__", [](const CollisionWorld& w) { return "<arcik.CollisionWorld " + std::to_string(w.size()) + " obstacles>"; });

  py::class_<CollisionOptions>(m, "CollisionOptions", "The robot's capsule model and the penalty (docs/collision.md).")
      .def(py::init([](int capsules_per_section, bool self_collision, double safety_margin, double penalty_weight) {
             CollisionOptions o;
             o.capsules_per_section = capsules_per_section;
             o.self_collision = self_collision;
             o.safety_margin = safety_margin;
             o.penalty_weight = penalty_weight;
             o.validate();
             return o;
           }),
           "capsules_per_section"_a = CollisionOptions{}.capsules_per_section, "self_collision"_a = true,
           "safety_margin"_a = CollisionOptions{}.safety_margin, "penalty_weight"_a = CollisionOptions{}.penalty_weight)
      .def_readonly("capsules_per_section", &CollisionOptions::capsules_per_section)
      .def_readonly("self_collision", &CollisionOptions::self_collision)
      .def_readonly("safety_margin", &CollisionOptions::safety_margin)
      .def_readonly("penalty_weight", &CollisionOptions::penalty_weight)
      .def("__repr__", [](const CollisionOptions& o) {
        return "CollisionOptions(capsules_per_section=" + std::to_string(o.capsules_per_section) +
               ", self_collision=" + (o.self_collision ? "True" : "False") + ", safety_margin=" + number(o.safety_margin) +
               ", penalty_weight=" + number(o.penalty_weight) + ")";
      });

  py::class_<ClosestPair>(m, "ClosestPair", "Where the clearance is: a capsule of the robot and an obstacle or another capsule.")
      .def_readonly("distance", &ClosestPair::distance, "signed, mm (negative: penetration; inf: nothing to check)")
      .def_readonly("capsule", &ClosestPair::capsule)
      .def_readonly("obstacle", &ClosestPair::obstacle, "obstacle index, -1 for a self pair")
      .def_readonly("other_capsule", &ClosestPair::other_capsule)
      .def_property_readonly("self_pair", &ClosestPair::self)
      .def_property_readonly("on_robot", [](const ClosestPair& c) { return toArray(Eigen::VectorXd(c.on_robot)); })
      .def_property_readonly("on_other", [](const ClosestPair& c) { return toArray(Eigen::VectorXd(c.on_other)); })
      .def("__repr__", [](const ClosestPair& c) {
        return "<arcik.ClosestPair distance=" + number(c.distance) + " capsule " + std::to_string(c.capsule) +
               (c.self() ? " - capsule " + std::to_string(c.other_capsule) : " - obstacle " + std::to_string(c.obstacle)) + ">";
      });

  py::class_<CollisionChecker, std::shared_ptr<CollisionChecker>>(
      m, "CollisionChecker", "A robot in a world: collision, clearance and closest points of configurations. Its methods are "
                             "reentrant: share it between threads.")
      .def(py::init([](std::shared_ptr<Robot> robot, std::shared_ptr<CollisionWorld> world, const py::object& options) {
             const CollisionOptions o = options.is_none() ? CollisionOptions{} : options.cast<CollisionOptions>();
             return std::make_shared<CollisionChecker>(std::shared_ptr<const Robot>(robot), std::shared_ptr<const CollisionWorld>(world), o);
           }),
           "robot"_a, "world"_a, "options"_a = py::none())
      .def_property_readonly("robot", [](const CollisionChecker& c) { return std::const_pointer_cast<Robot>(c.robotPtr()); })
      .def_property_readonly("world", [](const CollisionChecker& c) { return std::const_pointer_cast<CollisionWorld>(c.worldPtr()); })
      .def_property_readonly("options", &CollisionChecker::options)
      .def_property_readonly("num_capsules", &CollisionChecker::numCapsules)
      .def("in_collision", [](const CollisionChecker& c, const py::object& q) {
             const Eigen::VectorXd x = vectorArg(q, "q", c.robot().numVariables());
             py::gil_scoped_release release;
             auto scratch = c.makeScratch();
             return c.inCollision(x, scratch);
           }, "q"_a)
      .def("within_margin", [](const CollisionChecker& c, const py::object& q, double margin) {
             const Eigen::VectorXd x = vectorArg(q, "q", c.robot().numVariables());
             py::gil_scoped_release release;
             auto scratch = c.makeScratch();
             return c.withinMargin(x, scratch, margin);
           }, "q"_a, "margin"_a,
           "Whether some capsule comes closer than margin (mm) to an obstacle or a checked capsule: the "
           "collision penalty at that margin is not 0. Stops at the first such pair.")
      .def("clearance", [](const CollisionChecker& c, const py::object& q) {
             const Eigen::VectorXd x = vectorArg(q, "q", c.robot().numVariables());
             py::gil_scoped_release release;
             auto scratch = c.makeScratch();
             return c.clearance(x, scratch);
           }, "q"_a, "The minimum signed clearance, mm (obstacles and self pairs).")
      .def("closest_pair", [](const CollisionChecker& c, const py::object& q) {
             const Eigen::VectorXd x = vectorArg(q, "q", c.robot().numVariables());
             ClosestPair p;
             {
               py::gil_scoped_release release;
               auto scratch = c.makeScratch();
               p = c.closestPair(x, scratch);
             }
             return p;
           }, "q"_a)
      .def("clearances", [](const CollisionChecker& c, const py::object& q) {
             RowsArg rows = rowsArg(q, "q", c.robot().numVariables());
             py::array_t<double> out(rows.columns.cols());
             double* d = out.mutable_data();
             {
               py::gil_scoped_release release;
               auto scratch = c.makeScratch();
               for (Eigen::Index i = 0; i < rows.columns.cols(); ++i) d[i] = c.clearance(rows.columns.col(i), scratch);
             }
             return out;
           }, "q"_a, "Clearances (N,) of an (N, n) array of configurations.")
      .def("__repr__", [](const CollisionChecker& c) {
        return "<arcik.CollisionChecker " + c.robot().name() + ", " + std::to_string(c.world().size()) + " obstacles, " +
               std::to_string(c.numCapsules()) + " capsules>";
      });

  py::class_<CollisionPenalty, ResidualTerm, std::shared_ptr<CollisionPenalty>>(
      m, "CollisionPenalty", "The collision penalty w/2 sum max(0, margin - d_i)^2 as a cost term (the checker's options).")
      .def(py::init([](std::shared_ptr<CollisionChecker> c) { return std::make_shared<CollisionPenalty>(c); }), "checker"_a);

  py::class_<CollisionAwareResult>(m, "CollisionAwareResult", "A solve checked against the world: .ik is the solver's result.")
      .def_property_readonly("status", [](const CollisionAwareResult& r) { return toString(r.status); },
                             "'success', 'not_converged' or 'collides'")
      .def_property_readonly("success", &CollisionAwareResult::success)
      .def_readonly("ik", &CollisionAwareResult::ik)
      .def_readonly("collision_free", &CollisionAwareResult::collision_free)
      .def_readonly("clearance_mm", &CollisionAwareResult::clearance_mm)
      .def_readonly("closest", &CollisionAwareResult::closest)
      .def_property_readonly("q", [](const CollisionAwareResult& r) { return toArray(r.ik.q); })
      .def_property_readonly("tip", [](const CollisionAwareResult& r) { return toArray(Eigen::VectorXd(r.ik.tip)); })
      .def_property_readonly("error_mm", [](const CollisionAwareResult& r) { return r.ik.error_mm; })
      .def_property_readonly("evaluations", [](const CollisionAwareResult& r) { return r.ik.evaluations; })
      .def_property_readonly("time_ms", [](const CollisionAwareResult& r) { return r.ik.time_ms; })
      .def("__repr__", [](const CollisionAwareResult& r) {
        return std::string("<arcik.CollisionAwareResult ") + toString(r.status) + ": error_mm=" + number(r.ik.error_mm) +
               ", clearance_mm=" + number(r.clearance_mm) + ", evaluations=" + std::to_string(r.ik.evaluations) + ">";
      });

  m.def("solve_collision_aware",
        [](const PySolver& s, const IkProblem& problem, std::shared_ptr<CollisionChecker> checker, bool penalize,
           int free_attempts, ARCIK_OPTION_PARAMS) {
          const OptionArgs a = ARCIK_OPTION_VALUES;
          std::shared_ptr<StopToken> own;
          std::atomic<bool>& flag = stopFlag(a.stop, own);
          const SolveOptions o = solveOptions(problem.robot(), a, flag);
          CollisionAwareResult r;
          runReleased([&] { r = solveCollisionAware(*s.solver, problem, checker, o, penalize, free_attempts); }, flag);
          return r;
        },
        "solver"_a, "problem"_a, "checker"_a, py::kw_only(), "penalize"_a = true, "free_attempts"_a = kFreeAttempts,
        ARCIK_OPTION_KWARGS,
        "Solves with the collision penalty added (penalize=True) or the plain problem, then checks the result "
        "against the checker's world. With penalize and stop_at_tolerance, up to free_attempts solves without "
        "the penalty come first, the first clear of everything by the safety margin being the result "
        "(arcik/ik/collision_aware.hpp). Same options as Solver.solve.");
}

}  // namespace arcik::python
