// IK: goals of every type, problems and their cost terms, solvers by name with their parameters,
// solve and solve_batch with the GIL released and Ctrl-C as a stop request.

#include <memory>

#include "arcik/cost/closeness_term.hpp"
#include "arcik/cost/tendon_limit_term.hpp"
#include "arcik/ik/batch.hpp"
#include "arcik/ik/problem.hpp"
#include "arcik/ik/solver_registry.hpp"
#include "arcik/seed.hpp"
#include "common.hpp"
#include "ik_bindings.hpp"

namespace arcik::python {

using namespace pybind11::literals;

namespace {

// The options every solve call takes as keyword arguments (SolveOptions's defaults).
const char* kOptionsDoc =
    "Options: seed (every random choice flows from it), population, iterations, tolerance_mm, "
    "angle_tolerance_rad, max_evaluations (0 = none), time_limit_ms (0 = none), stop_at_tolerance, "
    "initial_guess (a configuration), stop (an arcik.StopToken). Ctrl-C ends the solve with its best so far "
    "(status 'cancelled').";

}  // namespace

SolveOptions solveOptions(const Robot& robot, const OptionArgs& a, std::atomic<bool>& stop) {
  SolveOptions o;
  try {
    o.seed = a.seed.cast<std::uint64_t>();
  } catch (const py::cast_error&) {
    throw ParameterError("seed", "must be an integer in 0..2^64-1 (got " + py::repr(a.seed).cast<std::string>() + ")");
  }
  o.population = a.population;
  o.iterations = a.iterations;
  o.tolerance_mm = a.tolerance_mm;
  o.angle_tolerance_rad = a.angle_tolerance_rad;
  o.max_evaluations = a.max_evaluations;
  o.time_limit_ms = a.time_limit_ms;
  o.stop_at_tolerance = a.stop_at_tolerance;
  if (!a.initial_guess.is_none()) o.initial_guess = vectorArg(a.initial_guess, "initial_guess", robot.numVariables());
  o.stop = &stop;
  o.validate(robot);
  return o;
}

std::atomic<bool>& stopFlag(const py::object& token, std::shared_ptr<StopToken>& own) {
  if (!token.is_none()) return token.cast<StopToken&>().flag;
  own = std::make_shared<StopToken>();
  return own->flag;
}

void bindSolveResult(py::module_& m) {
  py::class_<SolveResult>(m, "SolveResult", "The outcome of one solve: the best configuration and what it achieves.")
      .def_property_readonly("status", [](const SolveResult& r) { return toString(r.status); },
                             "'converged', 'budget_exhausted', 'time_limit' or 'cancelled'")
      .def_property_readonly("converged", &SolveResult::converged)
      .def_readonly("solver", &SolveResult::solver)
      .def_property_readonly("q", [](const SolveResult& r) { return toArray(r.q); }, "the best configuration (n,)")
      .def_property_readonly("tip", [](const SolveResult& r) { return toArray(Eigen::VectorXd(r.tip)); }, "its tip position (3,), mm")
      .def_property_readonly("tip_rotation", [](const SolveResult& r) { return toArray(Eigen::MatrixXd(r.tip_rotation)); })
      .def_property_readonly("goal_type", [](const SolveResult& r) { return toString(r.goal_type); })
      .def_readonly("error_mm", &SolveResult::error_mm, "position error ||target - tip||, mm")
      .def_readonly("angle_error_rad", &SolveResult::angle_error_rad)
      .def_readonly("objective", &SolveResult::objective)
      .def_readonly("term_values", &SolveResult::term_values, "each extra term's value, in IkProblem.terms order")
      .def_readonly("iterations", &SolveResult::iterations)
      .def_readonly("evaluations", &SolveResult::evaluations)
      .def_readonly("time_ms", &SolveResult::time_ms)
      .def_property_readonly("history", [](const SolveResult& r) {
        return toArray(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(r.history.data(), static_cast<Eigen::Index>(r.history.size()))));
      }, "best objective after initialisation and each iteration")
      .def_readonly("message", &SolveResult::message)
      .def("report", &SolveResult::report, "one line")
      .def("__repr__", [](const SolveResult& r) {
        return "<arcik.SolveResult " + r.solver + " " + toString(r.status) + ": error_mm=" + number(r.error_mm) +
               (r.goal_type != GoalType::position ? ", angle_error_rad=" + number(r.angle_error_rad) : "") +
               ", evaluations=" + std::to_string(r.evaluations) + ", time_ms=" + number(r.time_ms) + ">";
      });
}

namespace {

struct BatchResult {
  std::vector<SolveResult> results;
  int variables = 0;
  bool interrupted = false;
};

template <class F>
py::array_t<double> column(const BatchResult& b, F f) {
  py::array_t<double> a(static_cast<py::ssize_t>(b.results.size()));
  double* out = a.mutable_data();
  for (const auto& r : b.results) *out++ = static_cast<double>(f(r));
  return a;
}

TipGoal goalArg(const py::handle& target) {
  if (py::isinstance<TipGoal>(target)) return target.cast<TipGoal>();
  return TipGoal::atPosition(vector3Arg(target, "target"));
}

}  // namespace

void bindIk(py::module_& m) {
  py::class_<StopToken, std::shared_ptr<StopToken>>(
      m, "StopToken", "A stop request: pass as stop= to a solve, batch or plan; request() (from any thread) ends it "
                      "with its best so far.")
      .def(py::init<>())
      .def("request", [](StopToken& t) { t.flag.store(true); })
      .def("clear", [](StopToken& t) { t.flag.store(false); })
      .def_property_readonly("requested", [](const StopToken& t) { return t.flag.load(); })
      .def("__repr__", [](const StopToken& t) { return std::string("<arcik.StopToken requested=") + (t.flag.load() ? "True" : "False") + ">"; });

  py::class_<TipGoal>(m, "TipGoal",
                      "A tip goal: a position, a position with a tip direction (5-DoF), or a pose (6-DoF). "
                      "Build with TipGoal.at_position / with_direction / at_pose.")
      .def_static("at_position", [](const py::object& p) { return TipGoal::atPosition(vector3Arg(p, "position")); }, "position"_a)
      .def_static("with_direction", [](const py::object& p, const py::object& d, double angle_weight) {
                    TipGoal g = TipGoal::withDirection(vector3Arg(p, "position"), vector3Arg(d, "direction"));
                    g.angle_weight = angle_weight;
                    g.validate();
                    return g;
                  },
                  "position"_a, "direction"_a, "angle_weight"_a = 0.0,
                  "direction: the tip frame's z axis (normalised); angle_weight 0 = the default (mm per rad)")
      .def_static("at_pose", [](const py::object& p, const py::object& rotation, double angle_weight) {
                    TipGoal g = TipGoal::atPose(vector3Arg(p, "position"), Eigen::Matrix3d(matrixArg(rotation, "rotation", 3, 3)));
                    g.angle_weight = angle_weight;
                    g.validate();
                    return g;
                  },
                  "position"_a, "rotation"_a, "angle_weight"_a = 0.0)
      .def_property_readonly("type", [](const TipGoal& g) { return toString(g.type); }, "'position', 'direction' or 'pose'")
      .def_property_readonly("position", [](const TipGoal& g) { return toArray(Eigen::VectorXd(g.position)); })
      .def_property_readonly("direction", [](const TipGoal& g) { return toArray(Eigen::VectorXd(g.direction)); })
      .def_property_readonly("rotation", [](const TipGoal& g) { return toArray(Eigen::MatrixXd(g.rotation)); })
      .def_readonly("angle_weight", &TipGoal::angle_weight)
      .def("angle_error", [](const TipGoal& g, const py::object& r) {
             return angleError(g, Eigen::Matrix3d(matrixArg(r, "tip_rotation", 3, 3)));
           }, "tip_rotation"_a)
      .def("__repr__", [](const TipGoal& g) {
        const auto& p = g.position;
        return std::string("<arcik.TipGoal ") + toString(g.type) + " at (" + number(p.x()) + ", " + number(p.y()) + ", " +
               number(p.z()) + ")>";
      });

  py::class_<ResidualTerm, std::shared_ptr<ResidualTerm>>(m, "ResidualTerm", "An extra cost term r(q) added as 1/2 ||r||^2.")
      .def_property_readonly("name", &ResidualTerm::name)
      .def_property_readonly("size", &ResidualTerm::size)
      .def("__repr__", [](const ResidualTerm& t) { return "<arcik.ResidualTerm " + t.name() + ", " + std::to_string(t.size()) + " residuals>"; });
  py::class_<ClosenessTerm, ResidualTerm, std::shared_ptr<ClosenessTerm>>(
      m, "ClosenessTerm", "Closeness to a configuration: weight/2 ||q - seed||^2 (continuity along a motion).")
      .def(py::init([](const py::object& seed, double weight) {
             return std::make_shared<ClosenessTerm>(vectorArg(seed, "seed"), weight);
           }),
           "seed"_a, "weight"_a)
      .def_property_readonly("seed", [](const ClosenessTerm& t) { return toArray(t.seed()); })
      .def_property_readonly("weight", &ClosenessTerm::weight);
  py::class_<TendonLimitTerm, ResidualTerm, std::shared_ptr<TendonLimitTerm>>(
      m, "TendonLimitTerm", "A penalty on tendon displacements beyond their limits.")
      .def(py::init([](std::shared_ptr<Robot> robot, double weight) { return std::make_shared<TendonLimitTerm>(robot, weight); }),
           "robot"_a, "weight"_a = TendonLimitTerm::kDefaultWeight)
      .def_property_readonly("weight", &TendonLimitTerm::weight);

  py::class_<IkProblem, std::shared_ptr<IkProblem>>(
      m, "IkProblem",
      "An IK problem: a robot, a goal (a target position (3,) or a TipGoal) and extra cost terms. Immutable "
      "(with_target / with_goal / with_term return new problems); safe to share between threads.")
      .def(py::init([](std::shared_ptr<Robot> robot, const py::object& target) {
             return std::make_shared<IkProblem>(std::shared_ptr<const Robot>(robot), goalArg(target));
           }),
           "robot"_a, "target"_a)
      .def_property_readonly("robot", [](const IkProblem& p) { return std::const_pointer_cast<Robot>(p.robotPtr()); })
      .def_property_readonly("goal", &IkProblem::goal)
      .def_property_readonly("target", [](const IkProblem& p) { return toArray(Eigen::VectorXd(p.target())); })
      .def_property_readonly("angle_weight", &IkProblem::angleWeight)
      .def_property_readonly("terms", [](const IkProblem& p) {
        std::vector<std::shared_ptr<ResidualTerm>> out;
        for (const auto& t : p.terms()) out.push_back(std::const_pointer_cast<ResidualTerm>(t));
        return out;
      })
      .def("with_target", [](const IkProblem& p, const py::object& t) { return std::make_shared<IkProblem>(p.withTarget(vector3Arg(t, "target"))); }, "target"_a)
      .def("with_goal", [](const IkProblem& p, const TipGoal& g) { return std::make_shared<IkProblem>(p.withGoal(g)); }, "goal"_a)
      .def("with_term", [](const IkProblem& p, std::shared_ptr<ResidualTerm> t) {
             auto q = std::make_shared<IkProblem>(p);
             q->addTerm(t);
             return q;
           }, "term"_a, "A copy with the term added.")
      .def("objective", [](const IkProblem& p, const py::object& q) {
             auto ws = p.makeWorkspace();
             return p.objective(vectorArg(q, "q", p.robot().numVariables()), ws);
           }, "q"_a)
      .def("objectives", [](const IkProblem& p, const py::object& q) {
             RowsArg rows = rowsArg(q, "q", p.robot().numVariables());
             py::array_t<double> out(rows.columns.cols());
             Eigen::Map<Eigen::VectorXd> f(out.mutable_data(), rows.columns.cols());
             {
               py::gil_scoped_release release;
               auto ws = p.makeWorkspace();
               p.objectives(rows.columns, ws, f);
             }
             return out;
           }, "q"_a, "f(q) for an (N, n) array of configurations (N,).")
      .def("evaluate", [](const IkProblem& p, const py::object& q) {
             auto ws = p.makeWorkspace();
             const Evaluation e = p.evaluate(vectorArg(q, "q", p.robot().numVariables()), ws);
             py::dict d;
             d["tip"] = toArray(Eigen::VectorXd(e.tip));
             d["tip_rotation"] = toArray(Eigen::MatrixXd(e.tip_rotation));
             d["error_mm"] = e.error_mm;
             d["angle_error_rad"] = e.angle_error_rad;
             d["objective"] = e.objective;
             d["term_values"] = e.term_values;
             d["terms_satisfied"] = e.terms_satisfied;
             return d;
           }, "q"_a, "What q achieves: tip, tip_rotation, error_mm, angle_error_rad, objective, term_values, terms_satisfied.")
      .def("__repr__", [](const IkProblem& p) {
        const auto& t = p.target();
        return "<arcik.IkProblem " + p.robot().name() + ", " + toString(p.goal().type) + " goal at (" + number(t.x()) + ", " +
               number(t.y()) + ", " + number(t.z()) + "), " + std::to_string(p.terms().size()) + " extra terms>";
      });

  bindSolveResult(m);

  py::class_<PySolver>(m, "Solver", "A solver made by make_solver(name, **params); const, safe to share between threads.")
      .def_property_readonly("name", [](const PySolver& s) { return s.solver->name(); })
      .def_property_readonly("params", [](const PySolver& s) { return paramDict(solverParamValues(s.name, s.params)); },
                             "every parameter's value (given or default)")
      .def("solve",
           [](const PySolver& s, const IkProblem& problem, ARCIK_OPTION_PARAMS) {
             const OptionArgs a = ARCIK_OPTION_VALUES;
             std::shared_ptr<StopToken> own;
             std::atomic<bool>& flag = stopFlag(a.stop, own);
             const SolveOptions o = solveOptions(problem.robot(), a, flag);
             SolveResult r;
             runReleased([&] { r = s.solver->solve(problem, o); }, flag);
             return r;
           },
           "problem"_a, py::kw_only(), ARCIK_OPTION_KWARGS,
           (std::string("Solves the problem. ") + kOptionsDoc).c_str())
      .def("__repr__", [](const PySolver& s) {
        std::string r = "<arcik.Solver " + s.solver->name();
        for (const auto& [k, v] : s.params) r += " " + k + "=" + v.text();
        return r + ">";
      });

  m.def("make_solver",
        [](const std::string& name, py::kwargs kwargs) {
          PySolver s;
          s.params = paramMap(kwargs);
          s.solver = makeSolver(name, s.params);
          s.name = s.solver->name();
          return s;
        },
        "name"_a,
        "A solver by name or alias (solver_names()) with its parameters as keyword arguments, e.g. "
        "make_solver('abc', limit=50); a nested parameter 'pso.inertia' is pso__inertia=... "
        "Raises ParameterError naming an unknown or invalid parameter.");
  m.def("solver_names", &solverNames, "Every registered solver's name.");
  m.def("solver_info",
        [](const std::string& name) {
          const SolverInfo info = solverInfo(name);
          py::dict d;
          d["name"] = info.name;
          d["aliases"] = info.aliases;
          d["summary"] = info.summary;
          py::list params;
          for (const auto& p : info.params) {
            py::dict q;
            q["name"] = p.name;
            q["type"] = paramTypeName(p.type);
            q["range"] = p.rangeText();
            q["values"] = p.values;
            q["default"] = p.default_value;
            q["reference"] = p.reference;
            q["doc"] = p.doc;
            params.append(q);
          }
          d["params"] = params;
          return d;
        },
        "name"_a, "A solver's name, aliases, summary and parameters (name, type, range, default, reference, doc).");

  py::class_<BatchResult>(m, "BatchResult",
                          "The results of solve_batch, one per target: arrays over the batch (q (N, n), tip (N, 3), "
                          "error_mm, ...) and results[i] as a SolveResult.")
      .def("__len__", [](const BatchResult& b) { return b.results.size(); })
      .def("__getitem__", [](const BatchResult& b, py::ssize_t i) {
        const auto n = static_cast<py::ssize_t>(b.results.size());
        if (i < 0) i += n;
        if (i < 0 || i >= n) throw py::index_error("BatchResult index out of range");
        return b.results[static_cast<std::size_t>(i)];
      })
      .def_property_readonly("q", [](const BatchResult& b) {
        std::vector<Eigen::VectorXd> rows;
        rows.reserve(b.results.size());
        for (const auto& r : b.results) rows.push_back(r.q);
        return rowsArray(rows, b.variables);
      })
      .def_property_readonly("tip", [](const BatchResult& b) {
        std::vector<Eigen::Vector3d> tips;
        tips.reserve(b.results.size());
        for (const auto& r : b.results) tips.push_back(r.tip);
        return pointsArray(tips);
      })
      .def_property_readonly("error_mm", [](const BatchResult& b) { return column(b, [](const SolveResult& r) { return r.error_mm; }); })
      .def_property_readonly("angle_error_rad", [](const BatchResult& b) { return column(b, [](const SolveResult& r) { return r.angle_error_rad; }); })
      .def_property_readonly("objective", [](const BatchResult& b) { return column(b, [](const SolveResult& r) { return r.objective; }); })
      .def_property_readonly("time_ms", [](const BatchResult& b) { return column(b, [](const SolveResult& r) { return r.time_ms; }); })
      .def_property_readonly("evaluations", [](const BatchResult& b) {
        py::array_t<long long> a(static_cast<py::ssize_t>(b.results.size()));
        long long* out = a.mutable_data();
        for (const auto& r : b.results) *out++ = r.evaluations;
        return a;
      })
      .def_property_readonly("converged", [](const BatchResult& b) {
        py::array_t<bool> a(static_cast<py::ssize_t>(b.results.size()));
        bool* out = a.mutable_data();
        for (const auto& r : b.results) *out++ = r.converged();
        return a;
      })
      .def_property_readonly("status", [](const BatchResult& b) {
        std::vector<std::string> s;
        for (const auto& r : b.results) s.emplace_back(toString(r.status));
        return s;
      })
      .def_readonly("interrupted", &BatchResult::interrupted, "Ctrl-C ended the batch (the unfinished solves are 'cancelled')")
      .def_property_readonly("results", [](const BatchResult& b) { return b.results; })
      .def("__repr__", [](const BatchResult& b) {
        std::size_t converged = 0;
        for (const auto& r : b.results) converged += r.converged();
        return "<arcik.BatchResult " + std::to_string(b.results.size()) + " solves, " + std::to_string(converged) + " converged>";
      });

  m.def("solve_batch",
        [](const PySolver& s, const IkProblem& problem, const py::object& targets, int threads, const py::object& seeds,
           ARCIK_OPTION_PARAMS) {
          const OptionArgs a = ARCIK_OPTION_VALUES;
          std::shared_ptr<StopToken> own;
          std::atomic<bool>& flag = stopFlag(a.stop, own);
          const SolveOptions o = solveOptions(problem.robot(), a, flag);
          BatchResult b;
          b.variables = problem.robot().numVariables();
          const bool goal_list =
              py::isinstance<py::list>(targets) && py::len(targets) > 0 && py::isinstance<TipGoal>(targets.cast<py::list>()[0]);
          if (!seeds.is_none()) {
            if (!goal_list && !(py::isinstance<py::list>(targets) && py::len(targets) == 0))
              throw ParameterError("seeds", "is only taken with targets given as a list of TipGoals");
            std::vector<std::uint64_t> each;
            try {
              each = seeds.cast<std::vector<std::uint64_t>>();
            } catch (const py::cast_error&) {
              throw ParameterError("seeds", "must be a sequence of integers in 0..2^64-1, one per goal");
            }
            const std::vector<TipGoal> goals = targets.cast<std::vector<TipGoal>>();
            runReleased([&] { b.results = solveBatch(*s.solver, problem, goals, each, o, threads); }, flag, &b.interrupted);
          } else if (goal_list) {
            const std::vector<TipGoal> goals = targets.cast<std::vector<TipGoal>>();
            runReleased([&] { b.results = solveBatch(*s.solver, problem, goals, o, threads); }, flag, &b.interrupted);
          } else {
            const RowsArg rows = rowsArg(targets, "targets", 3);
            std::vector<Eigen::Vector3d> points(static_cast<std::size_t>(rows.columns.cols()));
            for (Eigen::Index i = 0; i < rows.columns.cols(); ++i) points[static_cast<std::size_t>(i)] = rows.columns.col(i);
            runReleased([&] { b.results = solveBatch(*s.solver, problem, points, o, threads); }, flag, &b.interrupted);
          }
          return b;
        },
        "solver"_a, "problem"_a, "targets"_a, py::kw_only(), "threads"_a = 1, "seeds"_a = py::none(), ARCIK_OPTION_KWARGS,
        (std::string("Solves problem.with_target(targets[i]) for every row of an (N, 3) array (or a list of TipGoals: "
                     "with_goal), on `threads` threads (0 = every core); solve i uses the seed batch_seed(seed, i), "
                     "or seeds[i] when seeds (one integer per goal; TipGoals only) is given, so the results do not "
                     "depend on the thread count. ") + kOptionsDoc).c_str());
  m.def("batch_seed", &batchSeed, "seed"_a, "index"_a, "The seed solve_batch gives target `index`.");
  m.def("derive_seed", &deriveSeed, "seed"_a, "stream"_a, "index"_a,
        "splitmix64(splitmix64(splitmix64(seed) ^ stream) ^ index): arcik's seed derivation (arcik/seed.hpp).");
}

}  // namespace arcik::python
