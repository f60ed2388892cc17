#include "arcik/ik/solver_params.hpp"

#include "arcik/ik/solvers/abc.hpp"
#include "arcik/ik/solvers/aco.hpp"
#include "arcik/ik/solvers/bat.hpp"
#include "arcik/ik/solvers/ga.hpp"
#include "arcik/ik/solvers/levenberg_marquardt.hpp"
#include "arcik/ik/solvers/pso.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"

// Each field once: name, member, range, reference, doc (the headers' comments say more).
namespace arcik {

using R = ParamRange;

const ParamDescription<AbcParams>& abcParameters() {
  using P = AbcParams;
  static const ParamDescription<P> d =
      ParamDescription<P>("AbcParams")
          .add("limit", &P::limit, R::atLeast(0), "Karaboga & Basturk 2007; Karaboga & Akay 2009",
               "trials without improvement before a food source is abandoned to a scout; 0 = food sources x dimension")
          .add("update", &P::update, {"karaboga", "paper"}, "Karaboga & Basturk 2007; Djedili et al. Eq. 2",
               "karaboga: one random dimension, phi in [-1, 1]; paper: every dimension, "
               "x_new = x_old + r (x_old - x_r), r in [0, 1]");
  return d;
}

const ParamDescription<AcoParams>& acoParameters() {
  using P = AcoParams;
  static const ParamDescription<P> d =
      ParamDescription<P>("AcoParams")
          .add("archive_size", &P::archive_size, R::closed(2, 1000000).orZero(), "Socha & Dorigo 2008",
               "k, solutions kept in the archive; 0 = the population")
          .add("q", &P::q, R::above(0.0), "Socha & Dorigo 2008", "locality: small q favours the best-ranked solutions")
          .add("xi", &P::xi, R::above(0.0), "Socha & Dorigo 2008",
               "speed of convergence: the Gaussians' spread relative to the archive's mean distance");
  return d;
}

const ParamDescription<BatParams>& batParameters() {
  using P = BatParams;
  static const ParamDescription<P> d =
      ParamDescription<P>("BatParams")
          .add("f_min", &P::f_min, R::atLeast(0.0), "Yang 2010, section 3.1", "lowest pulse frequency")
          .add("f_max", &P::f_max, R::above(0.0), "Yang 2010, section 3.1", "highest pulse frequency")
          .add("loudness", &P::loudness, R::leftOpen(0.0, 2.0), "Yang 2010, section 3.2", "initial loudness A_i^0")
          .add("pulse_rate", &P::pulse_rate, R::closed(0.0, 1.0), "Yang 2010, section 3.2",
               "initial pulse rate r_i^0 (tuned on the paper's target)")
          .add("alpha", &P::alpha, R::leftOpen(0.0, 1.0), "Yang 2010, Eq. 6", "loudness decay on acceptance")
          .add("gamma", &P::gamma, R::above(0.0), "Yang 2010, Eq. 6", "pulse-rate growth r = r0 (1 - exp(-gamma t))")
          .add("walk_scale", &P::walk_scale, R::leftOpen(0.0, 1.0), "Yang 2010, Eq. 5 (range-scaled)",
               "local-walk half-width as a fraction of each variable's range, times the mean loudness")
          .add("frequency", &P::frequency, {"yang", "paper"}, "Yang 2010, Eq. 2; Djedili et al. Eq. 6",
               "yang: f = f_min + (f_max - f_min) beta; paper: f = f_max gamma (f_max - f_min)")
          .rule("f_max", [](const P& p) { return p.f_max > p.f_min; }, "> f_min");
  return d;
}

const ParamDescription<GaParams>& gaParameters() {
  using P = GaParams;
  static const ParamDescription<P> d =
      ParamDescription<P>("GaParams")
          .add("tournament_size", &P::tournament_size, R::atLeast(1), "Goldberg & Deb 1991",
               "individuals per tournament (<= population; 1 = no selection pressure)")
          .add("crossover_probability", &P::crossover_probability, R::closed(0.0, 1.0), "Deb & Agrawal 1995",
               "probability that a selected pair is crossed")
          .add("sbx_variable_probability", &P::sbx_variable_probability, R::closed(0.0, 1.0), "Deb et al. 2002",
               "probability that SBX touches each variable of a crossed pair")
          .add("eta_c", &P::eta_c, R::closed(0.0, 1000.0), "Deb & Agrawal 1995", "SBX distribution index")
          .add("mutation_probability", &P::mutation_probability, R::closed(0.0, 1.0), "Deb & Goyal 1996",
               "per-variable mutation probability; 0 = 1/D")
          .add("eta_m", &P::eta_m, R::closed(0.0, 1000.0), "Deb & Goyal 1996",
               "polynomial mutation distribution index")
          .add("elite_count", &P::elite_count, R::atLeast(0), "De Jong 1975",
               "best individuals copied unchanged into the next generation (< population)");
  return d;
}

const ParamDescription<LmParams>& lmParameters() {
  using P = LmParams;
  static const ParamDescription<P> d =
      ParamDescription<P>("LmParams")
          .add("max_iterations", &P::max_iterations, R::closed(1, 100000), "Levenberg 1944; Marquardt 1963",
               "Jacobian evaluations per local run")
          .add("initial_damping", &P::initial_damping, R::above(0.0), "Marquardt 1963",
               "lambda_0 as a fraction of max diag(J^T J)")
          .add("min_step", &P::min_step, R::atLeast(0.0), "", "rad: a run ends when the projected step is shorter")
          .add("max_damping", &P::max_damping, R::above(0.0), "Nielsen 1999",
               "a run ends when lambda grows past this (no descent found)")
          .rule("max_damping", [](const P& p) { return p.max_damping > p.initial_damping; }, "> initial_damping");
  return d;
}

const ParamDescription<PsoParams>& psoParameters() {
  using P = PsoParams;
  static const ParamDescription<P> d =
      ParamDescription<P>("PsoParams")
          .add("inertia", &P::inertia, R::rightOpen(0.0, 1.0), "Shi & Eberhart 1998; Clerc & Kennedy 2002",
               "omega, the inertia weight")
          .add("cognitive", &P::cognitive, R::closed(0.0, 4.0), "Clerc & Kennedy 2002",
               "c1, pull towards the particle's own best")
          .add("social", &P::social, R::closed(0.0, 4.0), "Clerc & Kennedy 2002", "c2, pull towards the swarm's best")
          .add("max_velocity", &P::max_velocity, R::leftOpen(0.0, 1.0), "Eberhart & Shi 2000",
               "|v_j| <= max_velocity (ub_j - lb_j)")
          .add("synchronous", &P::synchronous, "Kennedy & Eberhart 1995",
               "true: every particle moves with the previous iteration's bests; false: the global best "
               "moves after each particle")
          .rule("social", [](const P& p) { return p.cognitive + p.social > 0.0; }, "cognitive + social > 0");
  return d;
}

const ParamDescription<PsoLmParams>& psoLmParameters() {
  using P = PsoLmParams;
  static const ParamDescription<P> d = ParamDescription<P>("PsoLmParams")
                                           .nest("pso", &P::pso, psoParameters())
                                           .nest("lm", &P::lm, lmParameters())
                                           .add("polish_every", &P::polish_every, R::atLeast(1), "",
                                                "swarm iterations between two Levenberg-Marquardt polishes");
  return d;
}

}  // namespace arcik
