// (6) solveBatch on 1 and 2 threads: wall time for the same random targets, results compared.
#include <sys/resource.h>

#include <thread>

#include "arcik/ik/batch.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/model/presets.hpp"
#include "sections.hpp"

namespace arcik::bench {

namespace {
// CPU time of the whole process (all threads), ns: with other jobs on the machine, wall time
// shows how much of it this run got, CPU time whether the second thread added work.
double processCpuNs() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1e9 * (u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e3 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

std::vector<Eigen::Vector3d> randomReachableTargets(const Robot& robot, int n, std::uint64_t seed);

void runBatchThreads(Context& ctx) {
  const Robot robot = dcmSCdcr();
  const int n = ctx.smoke ? 40 : 2000, repeats = ctx.smoke ? 1 : 9;
  const auto targets = randomReachableTargets(robot, n, ctx.seed + 1);
  const IkProblem base(robot, targets[0]);
  const auto solver = makeSolver("pso_lm");
  SolveOptions o;
  o.tolerance_mm = 1e-6;
  o.stop_at_tolerance = true;  // time to a solution
  o.seed = ctx.seed;
  std::vector<double> t1, t2, c1, c2;
  bool identical = true;
  for (int r = 0; r < repeats; ++r) {
    double t0 = nowNs(), u0 = processCpuNs();
    const auto a = solveBatch(*solver, base, targets, o, 1);
    t1.push_back(nowNs() - t0);
    c1.push_back(processCpuNs() - u0);
    t0 = nowNs();
    u0 = processCpuNs();
    const auto b = solveBatch(*solver, base, targets, o, 2);
    t2.push_back(nowNs() - t0);
    c2.push_back(processCpuNs() - u0);
    for (std::size_t i = 0; i < a.size(); ++i)
      identical = identical && a[i].q == b[i].q && a[i].evaluations == b[i].evaluations;
  }
  const double m1 = median(t1), m2 = median(t2), speedup = m1 / m2;
  emit("## 6. Batch solving on 1 and 2 threads\n\n");
  emit("solveBatch(pso_lm) on " + std::to_string(n) + " random reachable targets, tolerance 1e-6 mm; median of " +
       std::to_string(repeats) + " interleaved repeats. Hardware threads: " +
       std::to_string(std::thread::hardware_concurrency()) +
       ". CPU time is the process's user + system time: about equal on 1 and 2 threads means the second "
       "thread adds no work, so a wall-time speed-up below 2 is the machine's other load.\n\n");
  Table t({"threads", "wall time", "per target", "speed-up", "CPU time (all threads)", "results identical to 1 thread"});
  t.row({"1", duration(m1), duration(m1 / n), "1.00x", duration(median(c1)), "-"});
  t.row({"2", duration(m2), duration(m2 / n), fmt("%.2fx", speedup), duration(median(c2)), identical ? "yes" : "NO"});
  emit(t.markdown() + "\n");
  ctx.target("batch on 2 threads >= 1.8x one thread", fmt("%.2fx", speedup), speedup >= 1.8);
  ctx.target("batch results identical on 1 and 2 threads", identical ? "yes" : "no", identical);
}

}  // namespace arcik::bench
