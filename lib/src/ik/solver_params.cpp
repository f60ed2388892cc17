#include "arcik/ik/solver_params.hpp"

#include "arcik/ik/solvers/abc.hpp"
#include "arcik/ik/solvers/aco.hpp"
#include "arcik/ik/solvers/bat.hpp"
#include "arcik/ik/solvers/ga.hpp"
#include "arcik/ik/solvers/levenberg_marquardt.hpp"
#include "arcik/ik/solvers/pso.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"

namespace arcik {

namespace {

using R = ParamRange;

// The built-in solvers' descriptions, each field once: name, member, range, reference, doc (the
// headers' comments say more). One object, built on first use; pso_lm nests pso's and lm's.
// Thread safety: immutable after construction.
struct Descriptions {
  const ParamDescription<AbcParams> abc = ParamDescription<AbcParams>("AbcParams")
      .add("limit", &AbcParams::limit, R::atLeast(0), "Karaboga & Basturk 2007; Karaboga & Akay 2009",
           "trials without improvement before a food source is abandoned to a scout; 0 = food sources x dimension")
      .add("update", &AbcParams::update, {"karaboga", "paper"}, "Karaboga & Basturk 2007; Djedili et al. Eq. 2",
           "karaboga: one random dimension, phi in [-1, 1]; paper: every dimension, "
           "x_new = x_old + r (x_old - x_r), r in [0, 1]");

  const ParamDescription<AcoParams> aco = ParamDescription<AcoParams>("AcoParams")
      .add("archive_size", &AcoParams::archive_size, R::closed(2, 1000000).orZero(), "Socha & Dorigo 2008",
           "k, solutions kept in the archive; 0 = the population")
      .add("q", &AcoParams::q, R::above(0.0), "Socha & Dorigo 2008",
           "locality: small q favours the best-ranked solutions")
      .add("xi", &AcoParams::xi, R::above(0.0), "Socha & Dorigo 2008",
           "speed of convergence: the Gaussians' spread relative to the archive's mean distance");

  const ParamDescription<BatParams> bat = ParamDescription<BatParams>("BatParams")
      .add("f_min", &BatParams::f_min, R::atLeast(0.0), "Yang 2010, section 3.1", "lowest pulse frequency")
      .add("f_max", &BatParams::f_max, R::above(0.0), "Yang 2010, section 3.1", "highest pulse frequency")
      .add("loudness", &BatParams::loudness, R::leftOpen(0.0, 2.0), "Yang 2010, section 3.2", "initial loudness A_i^0")
      .add("pulse_rate", &BatParams::pulse_rate, R::closed(0.0, 1.0), "Yang 2010, section 3.2",
           "initial pulse rate r_i^0 (tuned on the paper's target)")
      .add("alpha", &BatParams::alpha, R::leftOpen(0.0, 1.0), "Yang 2010, Eq. 6", "loudness decay on acceptance")
      .add("gamma", &BatParams::gamma, R::above(0.0), "Yang 2010, Eq. 6",
           "pulse-rate growth r = r0 (1 - exp(-gamma t))")
      .add("walk_scale", &BatParams::walk_scale, R::leftOpen(0.0, 1.0), "Yang 2010, Eq. 5 (range-scaled)",
           "local-walk half-width as a fraction of each variable's range, times the mean loudness")
      .add("frequency", &BatParams::frequency, {"yang", "paper"}, "Yang 2010, Eq. 2; Djedili et al. Eq. 6",
           "yang: f = f_min + (f_max - f_min) beta; paper: f = f_max gamma (f_max - f_min)")
      .rule("f_max", [](const BatParams& p) { return p.f_max > p.f_min; }, "> f_min");

  const ParamDescription<GaParams> ga = ParamDescription<GaParams>("GaParams")
      .add("tournament_size", &GaParams::tournament_size, R::atLeast(1), "Goldberg & Deb 1991",
           "individuals per tournament (<= population; 1 = no selection pressure)")
      .add("crossover_probability", &GaParams::crossover_probability, R::closed(0.0, 1.0), "Deb & Agrawal 1995",
           "probability that a selected pair is crossed")
      .add("sbx_variable_probability", &GaParams::sbx_variable_probability, R::closed(0.0, 1.0), "Deb et al. 2002",
           "probability that SBX touches each variable of a crossed pair")
      .add("eta_c", &GaParams::eta_c, R::closed(0.0, 1000.0), "Deb & Agrawal 1995", "SBX distribution index")
      .add("mutation_probability", &GaParams::mutation_probability, R::closed(0.0, 1.0), "Deb & Goyal 1996",
           "per-variable mutation probability; 0 = 1/D")
      .add("eta_m", &GaParams::eta_m, R::closed(0.0, 1000.0), "Deb & Goyal 1996",
           "polynomial mutation distribution index")
      .add("elite_count", &GaParams::elite_count, R::atLeast(0), "De Jong 1975",
           "best individuals copied unchanged into the next generation (< population)");

  const ParamDescription<LmParams> lm = ParamDescription<LmParams>("LmParams")
      .add("max_iterations", &LmParams::max_iterations, R::closed(1, 100000), "Levenberg 1944; Marquardt 1963",
           "Jacobian evaluations per local run")
      .add("initial_damping", &LmParams::initial_damping, R::above(0.0), "Marquardt 1963",
           "lambda_0 as a fraction of max diag(J^T J)")
      .add("min_step", &LmParams::min_step, R::atLeast(0.0), "", "rad: a run ends when the projected step is shorter")
      .add("max_damping", &LmParams::max_damping, R::above(0.0), "Nielsen 1999",
           "a run ends when lambda grows past this (no descent found)")
      .add("stall_iterations", &LmParams::stall_iterations, R::closed(0, kMaxStallIterations), "",
           "a run ends when its objective fell by less than stall_decrease over this many iterations (checked from twice as many on); 0 = off")
      .add("stall_decrease", &LmParams::stall_decrease, R::rightOpen(0.0, 1.0), "",
           "the fraction by which the objective must fall over any stall_iterations; 0 also turns the test off")
      .add("gradient_tolerance", &LmParams::gradient_tolerance, R::rightOpen(0.0, 1.0), "More, Garbow & Hillstrom 1980 (MINPACK gtol)",
           "a run ends at a stationary point: |J_j^T r| <= gtol |J_j| |r| for every free column j, the objective no longer halving, from the 8th iteration on; 0 = off")
      .rule("max_damping", [](const LmParams& p) { return p.max_damping > p.initial_damping; }, "> initial_damping");

  const ParamDescription<PsoParams> pso = ParamDescription<PsoParams>("PsoParams")
      .add("inertia", &PsoParams::inertia, R::rightOpen(0.0, 1.0), "Shi & Eberhart 1998; Clerc & Kennedy 2002",
           "omega, the inertia weight")
      .add("cognitive", &PsoParams::cognitive, R::closed(0.0, 4.0), "Clerc & Kennedy 2002",
           "c1, pull towards the particle's own best")
      .add("social", &PsoParams::social, R::closed(0.0, 4.0), "Clerc & Kennedy 2002",
           "c2, pull towards the swarm's best")
      .add("max_velocity", &PsoParams::max_velocity, R::leftOpen(0.0, 1.0), "Eberhart & Shi 2000",
           "|v_j| <= max_velocity (ub_j - lb_j)")
      .add("synchronous", &PsoParams::synchronous, "Kennedy & Eberhart 1995",
           "true: every particle moves with the previous iteration's bests; false: the global best "
           "moves after each particle")
      .rule("social", [](const PsoParams& p) { return p.cognitive + p.social > 0.0; }, "cognitive + social > 0");

  const ParamDescription<PsoLmParams> pso_lm = ParamDescription<PsoLmParams>("PsoLmParams")
      .nest("pso", &PsoLmParams::pso, pso)
      .nest("lm", &PsoLmParams::lm, lm)
      .add("polish_every", &PsoLmParams::polish_every, R::atLeast(1), "",
           "swarm iterations between two Levenberg-Marquardt polishes")
      .add("restart_samples", &PsoLmParams::restart_samples, R::closed(1, 100000), "Rinnooy Kan & Timmer 1987",
           "a restart polishes the best of this many uniform points (1: one uniform point; pose goals and problems with terms: always one)")
      .add("restart_exclusion", &PsoLmParams::restart_exclusion, R::closed(0.0, 1.0), "Rinnooy Kan & Timmer 1987",
           "restart points closer than this (in units of each variable's range) to a local minimum found before are skipped; 0 = none");
};

const Descriptions& descriptions() {
  static const Descriptions d;
  return d;
}

}  // namespace

const ParamDescription<AbcParams>& abcParameters() { return descriptions().abc; }
const ParamDescription<AcoParams>& acoParameters() { return descriptions().aco; }
const ParamDescription<BatParams>& batParameters() { return descriptions().bat; }
const ParamDescription<GaParams>& gaParameters() { return descriptions().ga; }
const ParamDescription<LmParams>& lmParameters() { return descriptions().lm; }
const ParamDescription<PsoParams>& psoParameters() { return descriptions().pso; }
const ParamDescription<PsoLmParams>& psoLmParameters() { return descriptions().pso_lm; }

}  // namespace arcik
