#!/usr/bin/env bash
# check_params.sh BIN TESTBIN SOURCE DIR: solver parameters by name on the command line and in
# scenes (docs/solvers.md "Parameters", docs/plan_scene.md): --param over the scene's params,
# bad keys and values exit 2 with one line naming the key, plan_scene --list-solvers, the JSON
# records of every parameter, and a solver registered by a program of one's own
# (TESTBIN/registered_solver_apps: a toy random search and the docs' differential evolution,
# "de") run by name through plan_scene and paper_experiments.
set -u
BIN=$1 TESTBIN=$2 SOURCE=$3 DIR=$4
PY=/usr/bin/python3
[ -x $PY ] || PY=python3
rm -rf "$DIR" && mkdir -p "$DIR"
cd "$DIR" || exit 1
fail() { echo "check_params: FAILED: $*" >&2; exit 1; }
TINY=$SOURCE/tests/scenes/outputs/tiny.yaml
PLAN="$BIN/plan_scene"
EXP="$BIN/paper_experiments"
USER_PROG="$TESTBIN/registered_solver_apps"

# json FILE PYTHON-EXPR: the expression (over d, the parsed file) must be true.
json() { $PY -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)" || fail "$1: $2"; }
# refused EXPECTED-TEXT PROGRAM ARGS...: exit 2, exactly one stderr line containing the text, no stdout.
refused() {
  local want=$1; shift
  "$@" >out.txt 2>err.txt
  local rc=$?
  [ $rc -eq 2 ] || fail "$* exited $rc, not 2: $(cat err.txt)"
  [ "$(wc -l <err.txt)" -eq 1 ] || fail "$*: not one line: $(cat err.txt)"
  [ ! -s out.txt ] || fail "$*: wrote to stdout"
  grep -qF -- "$want" err.txt || fail "$*: '$want' not in: $(cat err.txt)"
}
# ran PROGRAM ARGS...: exit 0 or 3 (solved or not: the tiny budget decides, not the parameters).
ran() {
  "$@" >out.txt 2>err.txt
  local rc=$?
  [ $rc -eq 0 ] || [ $rc -eq 3 ] || fail "$* exited $rc: $(cat err.txt)"
}

# --list-solvers: one line per solver, the alias beside its solver, no scene needed.
"$PLAN" --list-solvers >list.txt || fail "--list-solvers exited $?"
[ "$(wc -l <list.txt)" -eq 7 ] || fail "--list-solvers: not 7 lines: $(cat list.txt)"
grep -q '^ba (also bat): Bat algorithm' list.txt || fail "--list-solvers: no 'ba (also bat)' line"
grep -q '^abc: .*parameters: limit, update$' list.txt || fail "--list-solvers: abc's parameters"

# --param over the scene's solver (tiny.yaml: pso) and over --solver; aliases accepted.
ran "$PLAN" "$TINY" --quiet --no-figure --out a.json --param inertia=0.5 --param synchronous=true
json a.json "d['solver'] == 'pso' and d['solver_params']['inertia'] == 0.5 and d['solver_params']['synchronous'] is True"
ran "$PLAN" "$TINY" --quiet --no-figure --out b.json --solver bat --param frequency=paper --param f_max=3
json b.json "d['solver'] == 'ba' and d['solver_params']['frequency'] == 'paper' and d['solver_params']['f_max'] == 3.0"
json b.json "d['solver_params']['f_min'] == 0.0 and len(d['solver_params']) == 8"

# A scene's params, overridden by --param, dropped with another --solver.
sed 's/^  name: pso$/  name: abc\n  params: {limit: 40, update: paper}/' "$TINY" >abc.yaml
grep -q 'limit: 40' abc.yaml || fail "abc.yaml not written"
ran "$PLAN" abc.yaml --quiet --no-figure --out c.json
json c.json "d['solver'] == 'abc' and d['solver_params'] == {'limit': 40, 'update': 'paper'}"
ran "$PLAN" abc.yaml --quiet --no-figure --out d.json --param limit=41
json d.json "d['solver_params'] == {'limit': 41, 'update': 'paper'}"
ran "$PLAN" abc.yaml --quiet --no-figure --out e.json --solver pso
json e.json "d['solver'] == 'pso' and d['solver_params']['inertia'] == 0.7298"

# Bad keys and values: exit 2, one line naming the key.
refused "plan_scene: error: --param limt: solver 'abc' has no parameter 'limt'; did you mean 'limit'?" \
  "$PLAN" abc.yaml --quiet --no-figure --out x.json --param limt=5
refused "--param limit: must be an integer >= 0 (got -1)" "$PLAN" abc.yaml --quiet --out x.json --param limit=-1
refused "--param update: must be one of karaboga, paper (got papr); did you mean 'paper'?" \
  "$PLAN" abc.yaml --quiet --out x.json --param update=papr
refused "--param inertia: solver 'pso_lm' has no parameter 'inertia'; did you mean 'pso.inertia'?" \
  "$PLAN" abc.yaml --quiet --out x.json --solver pso_lm --param inertia=0.5
refused "--param f_max: must be > f_min" "$PLAN" "$TINY" --quiet --out x.json --solver ba --param f_min=3
refused "--param: expected key=value" "$PLAN" "$TINY" --quiet --out x.json --param limit
refused "--param limit: given twice" "$PLAN" abc.yaml --quiet --out x.json --param limit=1 --param limit=2
refused "--solver: unknown solver 'abcc'; did you mean 'abc'?" "$PLAN" "$TINY" --quiet --out x.json --solver abcc
[ ! -e x.json ] || fail "a refused run wrote x.json"

# paper_experiments: each --param goes to the listed solvers that have it.
"$EXP" --solvers abc,bat --param limit=7 --param frequency=paper --runs 2 --points 2 --population 4 --iterations 2 \
  --no-figures --quiet --no-warm-up --out-dir exp >/dev/null 2>err.txt || fail "paper_experiments --param: $(cat err.txt)"
json exp/results.json "d['solvers'] == ['abc', 'ba'] and d['solver_params']['abc']['limit'] == 7"
json exp/results.json "d['solver_params']['ba']['frequency'] == 'paper' and d['solver_params']['abc']['update'] == 'karaboga'"
refused "paper_experiments: error: --param limit: no listed solver has this parameter" \
  "$EXP" --solvers pso --param limit=7 --no-figures --quiet --out-dir exp_bad
refused "--param limit: must be an integer >= 0 (got -3) (solver abc)" \
  "$EXP" --solvers abc --param limit=-3 --no-figures --quiet --out-dir exp_bad
[ ! -e exp_bad ] || fail "a refused paper_experiments made exp_bad"

# A solver registered by a program of one's own, by name and alias, with its parameter.
"$USER_PROG" plan_scene --list-solvers >user_list.txt || fail "registered: --list-solvers exited $?"
grep -q '^random_search (also rs): Uniform random search' user_list.txt || fail "registered: not listed"
ran "$USER_PROG" plan_scene "$TINY" --quiet --no-figure --out r.json --solver rs --param samples=3
json r.json "d['solver'] == 'random_search' and d['solver_params'] == {'samples': 3}"
json r.json "d['runs'][0]['evaluations'] == 1 + 3" 
refused "--param samples: must be 0 or an integer in [1, 100000] (got -2)" \
  "$USER_PROG" plan_scene "$TINY" --quiet --out x.json --solver random_search --param samples=-2
sed 's/^  name: pso$/  name: random_search\n  params: {samples: 5}/' "$TINY" >rs.yaml
ran "$USER_PROG" plan_scene rs.yaml --quiet --no-figure --out s.json
json s.json "d['solver'] == 'random_search' and d['solver_params'] == {'samples': 5}"
"$USER_PROG" paper_experiments --solvers random_search,pso --param samples=2 --runs 2 --points 2 --no-figures --quiet \
  --out-dir user_exp >/dev/null 2>err.txt || fail "registered: paper_experiments: $(cat err.txt)"
json user_exp/results.json "d['solvers'] == ['random_search', 'pso'] and d['solver_params']['random_search'] == {'samples': 2}"
json user_exp/results.json "all(r['solver'] in ('random_search', 'pso') for r in d['experiment1']['records'])"
# The docs' example, differential evolution, registered as "de" with its DeParams described.
grep -q '^de: Differential evolution DE/rand/1/bin (Storn & Price 1997).*parameters: weight, crossover$' user_list.txt \
  || fail "registered: de not listed with its parameters: $(cat user_list.txt)"
sed 's/^  population: 2$/  population: 8/; s/^  iterations: 1$/  iterations: 5/' "$TINY" >de.yaml
grep -q 'population: 8' de.yaml || fail "de.yaml not written"
ran "$USER_PROG" plan_scene de.yaml --quiet --no-figure --out de.json --solver de --param weight=0.7
json de.json "d['solver'] == 'de' and d['solver_params'] == {'weight': 0.7, 'crossover': 0.9}"
json de.json "d['runs'][0]['evaluations'] >= 8 and d['runs'][0]['error_mm'] >= 0"
refused "--param crossover: must be in [0, 1] (got 1.5)" \
  "$USER_PROG" plan_scene de.yaml --quiet --out x.json --solver de --param crossover=1.5
refused "--param weight: must be in (0, 2] (got 0)" \
  "$USER_PROG" plan_scene de.yaml --quiet --out x.json --solver de --param weight=0
"$USER_PROG" paper_experiments --solvers abc,de --param crossover=0.8 --runs 3 --points 2 --population 8 --iterations 5 \
  --no-figures --quiet --no-warm-up --out-dir de_exp >de_tables.md 2>err.txt || fail "registered: paper_experiments de: $(cat err.txt)"
json de_exp/results.json "d['solvers'] == ['abc', 'de'] and d['solver_params']['de'] == {'weight': 0.5, 'crossover': 0.8}"
json de_exp/results.json "sum(r['solver'] == 'de' for r in d['experiment1']['records']) == 3"
json de_exp/results.json "sum(r['solver'] == 'de' for r in d['experiment2']['records']) == 2"
json de_exp/results.json "[s['solver'] for s in d['experiment1']['summaries']] == ['abc', 'de']"
grep -q '^| de | arcik |' de_tables.md || fail "registered: Table 2 has no de row"
# The paper form applies to the built-ins it names and runs de on the paper's robot.
"$USER_PROG" paper_experiments --form paper --solvers de,ba --runs 2 --points 2 --population 8 --iterations 5 \
  --no-figures --quiet --no-warm-up --out-dir de_paper >/dev/null 2>err.txt || fail "registered: de --form paper: $(cat err.txt)"
json de_paper/results.json "d['form'] == 'paper' and d['robot_rotation'] == 'paper' and d['solver_params']['ba']['frequency'] == 'paper'"
json de_paper/results.json "d['solver_params']['de'] == {'weight': 0.5, 'crossover': 0.9}"
# The programs themselves do not know it.
refused "unknown solver 'de'" "$PLAN" "$TINY" --quiet --out x.json --solver de
refused "unknown solver 'random_search'" "$PLAN" "$TINY" --quiet --out x.json --solver random_search
echo "check_params: all passed"
