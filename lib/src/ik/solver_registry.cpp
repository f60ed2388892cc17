#include "arcik/ik/solver_registry.hpp"

#include <algorithm>
#include <cctype>
#include <mutex>

#include "arcik/errors.hpp"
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

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool validName(const std::string& s) {
  return !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](unsigned char c) {
           return std::islower(c) || std::isdigit(c) || c == '_';
         });
}

struct Entry {
  SolverInfo info;
  SolverFactory factory;
};

class Registry {
 public:
  Registry() {
    add<AbcParams>({"abc", {}, "Artificial bee colony (Karaboga & Basturk 2007)", {}}, abcParameters(),
                   [](const AbcParams& p) { return std::make_unique<AbcSolver>(p); });
    add<AcoParams>({"aco", {}, "Ant colony optimisation for continuous domains, ACO_R (Socha & Dorigo 2008)", {}},
                   acoParameters(), [](const AcoParams& p) { return std::make_unique<AcoSolver>(p); });
    add<BatParams>({"ba", {"bat"}, "Bat algorithm (Yang 2010)", {}}, batParameters(),
                   [](const BatParams& p) { return std::make_unique<BatSolver>(p); });
    add<GaParams>({"ga", {}, "Real-coded genetic algorithm: tournament, SBX, polynomial mutation (Deb 2002)", {}},
                  gaParameters(), [](const GaParams& p) { return std::make_unique<GaSolver>(p); });
    add<PsoParams>({"pso", {}, "Particle swarm optimisation (Kennedy & Eberhart 1995, Shi & Eberhart 1998)", {}},
                   psoParameters(), [](const PsoParams& p) { return std::make_unique<PsoSolver>(p); });
    add<LmParams>({"lm", {}, "Multi-start projected Levenberg-Marquardt (Marquardt 1963)", {}}, lmParameters(),
                  [](const LmParams& p) { return std::make_unique<LmSolver>(p); });
    add<PsoLmParams>({"pso_lm", {}, "PSO with Levenberg-Marquardt polishing (the default)", {}}, psoLmParameters(),
                     [](const PsoLmParams& p) { return std::make_unique<PsoLmSolver>(p); });
  }

  void add(SolverInfo info, SolverFactory factory) {
    if (!factory) throw ParameterError("solver", "registering '" + info.name + "': the factory is empty");
    std::vector<std::string> names{info.name};
    names.insert(names.end(), info.aliases.begin(), info.aliases.end());
    const std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string& n = names[i];
      if (!validName(n))
        throw ParameterError("solver", "cannot register '" + n.substr(0, 64) +
                                           "': names are 1-64 lower-case letters, digits and '_'");
      if (findLocked(n) || std::find(names.begin(), names.begin() + static_cast<long>(i), n) != names.begin() + static_cast<long>(i))
        throw ParameterError("solver", "cannot register '" + n + "': the name is taken");
    }
    entries_.push_back(Entry{std::move(info), std::move(factory)});
  }

  template <class P, class Make>
  void add(SolverInfo info, const ParamDescription<P>& params, Make make) {
    info.params = params.params();
    add(std::move(info), [&params, make](const ParamMap& values) -> std::unique_ptr<Solver> {
      return make(params.make(values));
    });
  }

  // A copy, so that callers use it without the lock.
  Entry find(const std::string& name) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const Entry* e = findLocked(lower(name))) return *e;
    std::vector<std::string> known;
    for (const auto& e : entries_) {
      known.push_back(e.info.name);
      known.insert(known.end(), e.info.aliases.begin(), e.info.aliases.end());
    }
    const std::string hint = didYouMeanHint(lower(name), known);
    throw ParameterError("solver", "unknown solver '" + name.substr(0, 64) + "'" + hint +
                                       (hint.empty() ? "; known solvers: " : " (known solvers: ") +
                                       joinedNames(known) + (hint.empty() ? "" : ")"));
  }

  bool has(const std::string& name) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return findLocked(lower(name)) != nullptr;
  }

  std::vector<SolverInfo> infos() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<SolverInfo> out;
    for (const auto& e : entries_) out.push_back(e.info);
    return out;
  }

 private:
  const Entry* findLocked(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.info.name == name || std::find(e.info.aliases.begin(), e.info.aliases.end(), name) != e.info.aliases.end())
        return &e;
    return nullptr;
  }

  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
};

Registry& registry() {
  static Registry r;  // built-ins registered on first use (no static-initialisation order issue)
  return r;
}

}  // namespace

void registerSolver(SolverInfo info, SolverFactory factory) { registry().add(std::move(info), std::move(factory)); }

std::unique_ptr<Solver> makeSolver(const std::string& name, const ParamMap& params) {
  const Entry e = registry().find(name);
  std::vector<std::string> known;
  for (const auto& p : e.info.params) known.push_back(p.name);
  for (const auto& [key, value] : params) {
    (void)value;
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string hint = didYouMeanHint(key, known);
    throw ParameterError(key.substr(0, 64), "solver '" + e.info.name + "' has no parameter '" + key.substr(0, 64) + "'" +
                                                (hint.empty() ? (known.empty() ? " (it has none)"
                                                                               : " (known: " + joinedNames(known) + ")")
                                                              : hint));
  }
  return e.factory(params);
}

std::vector<std::string> solverNames() {
  std::vector<std::string> out;
  for (const auto& i : registry().infos()) out.push_back(i.name);
  return out;
}

std::vector<std::string> solverNamesAndAliases() {
  std::vector<std::string> out;
  for (const auto& i : registry().infos()) {
    out.push_back(i.name);
    out.insert(out.end(), i.aliases.begin(), i.aliases.end());
  }
  return out;
}

std::vector<SolverInfo> registeredSolvers() { return registry().infos(); }

SolverInfo solverInfo(const std::string& name) { return registry().find(name).info; }

bool hasSolver(const std::string& name) { return registry().has(name); }

ParamMap solverParamValues(const std::string& name, const ParamMap& params) {
  makeSolver(name, params);  // every key known, every value allowed
  ParamMap out;
  for (const ParamInfo& p : solverInfo(name).params) {
    const auto given = params.find(p.name);
    ParamValue typed(false);
    p.check(given != params.end() ? given->second : ParamValue(p.default_value), &typed);
    if (p.type == ParamType::Enum) typed = ParamValue(p.values.at(static_cast<std::size_t>(std::get<long long>(typed.value()))));
    out.emplace(p.name, typed);
  }
  return out;
}

std::string solverListText() {
  std::string s;
  for (const auto& i : registry().infos()) {
    s += i.name;
    if (!i.aliases.empty()) s += " (also " + joinedNames(i.aliases) + ")";
    s += ": " + i.summary;
    std::vector<std::string> names;
    for (const auto& p : i.params) names.push_back(p.name);
    s += names.empty() ? "; no parameters" : "; parameters: " + joinedNames(names);
    s += "\n";
  }
  return s;
}

std::string solverParamsMarkdown() {
  // Cells must not break the table: '|' is escaped.
  auto cell = [](std::string t) {
    std::string out;
    for (char c : t) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string s;
  for (const auto& i : registry().infos()) {
    s += "#### `" + i.name + "`";
    for (const auto& a : i.aliases) s += " / `" + a + "`";
    s += "\n\n" + i.summary + ".\n\n";
    if (i.params.empty()) {
      s += "No parameters.\n\n";
      continue;
    }
    s += "| parameter | type | allowed | default | reference | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto& p : i.params)
      s += "| `" + p.name + "` | " + paramTypeName(p.type) + " | " + cell(p.rangeText()) + " | `" + p.default_value +
           "` | " + cell(p.reference.empty() ? "-" : p.reference) + " | " + cell(p.doc) + " |\n";
    s += "\n";
  }
  return s;
}

}  // namespace arcik
