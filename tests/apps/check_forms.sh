#!/usr/bin/env bash
# check_forms.sh PROGRAM DIR: paper_experiments --form (docs/experiments.md, "Two readings of the
# paper"): the default is the canonical form; --form paper runs ABC update=paper, BA
# frequency=paper and the paper's robot rotation, and its records say so; --form both writes each
# form's complete outputs under DIR/canonical and DIR/paper and both side by side at the top;
# bad values exit 2 with one line and write nothing.
set -u
EXP=$1 DIR=$2
PY=/usr/bin/python3
[ -x $PY ] || PY=python3
rm -rf "$DIR" && mkdir -p "$DIR"
cd "$DIR" || exit 1
fail() { echo "check_forms: FAILED: $*" >&2; exit 1; }
json() { $PY -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)" || fail "$1: $2"; }
refused() {
  local want=$1; shift
  "$@" >out.txt 2>err.txt
  local rc=$?
  [ $rc -eq 2 ] || fail "$* exited $rc, not 2: $(cat err.txt)"
  [ "$(wc -l <err.txt)" -eq 1 ] || fail "$*: not one line: $(cat err.txt)"
  [ ! -s out.txt ] || fail "$*: wrote to stdout"
  grep -qF -- "$want" err.txt || fail "$*: '$want' not in: $(cat err.txt)"
}
SMALL="--solvers abc,ba,pso --runs 3 --points 2 --population 6 --iterations 4 --no-figures --quiet --no-warm-up"

# The default: canonical, the records say so, the parameters are the canonical ones.
"$EXP" $SMALL --out-dir c >c.txt 2>err.txt || fail "default form: $(cat err.txt)"
json c/results.json "d['form'] == 'canonical' and d['robot_rotation'] == 'webster_jones'"
json c/results.json "d['experiment1']['form'] == 'canonical' and d['experiment2']['form'] == 'canonical'"
json c/results.json "d['solver_params']['abc']['update'] == 'karaboga' and d['solver_params']['ba']['frequency'] == 'yang'"
grep -q '^## Table 2 (canonical form)' c/tables.md || fail "c/tables.md: no canonical Table 2 heading"

# --form paper: every table and every solver's parameters say paper; pso is unchanged.
"$EXP" $SMALL --form paper --out-dir p >p.txt 2>err.txt || fail "--form paper: $(cat err.txt)"
json p/results.json "d['form'] == 'paper' and d['robot_rotation'] == 'paper'"
json p/results.json "d['experiment1']['form'] == 'paper' and d['experiment2']['form'] == 'paper'"
json p/results.json "d['solver_params']['abc']['update'] == 'paper' and d['solver_params']['ba']['frequency'] == 'paper'"
json p/results.json "d['solver_params']['pso'] == json.load(open('c/results.json'))['solver_params']['pso']"
grep -q '^## Table 3 (paper form)' p/tables.md || fail "p/tables.md: no paper Table 3 heading"
# Another reading gives other numbers (same seeds): the form is not a label only.
json p/results.json "[r['error_mm'] for r in d['experiment1']['records']] != [r['error_mm'] for r in json.load(open('c/results.json'))['experiment1']['records']]"
# pso differs only by the robot's rotation; its records must differ too (the target needs a bent pi/2 module).
json p/results.json "[r['q'] for r in d['experiment1']['records'] if r['solver'] == 'pso'] != [r['q'] for r in json.load(open('c/results.json'))['experiment1']['records'] if r['solver'] == 'pso']"

# --form both: the two complete sets, identical to the single-form runs, and both at the top.
"$EXP" $SMALL --form both --out-dir b >b.txt 2>err.txt || fail "--form both: $(cat err.txt)"
for f in canonical/exp1_runs.csv canonical/exp2_points.csv canonical/results.json canonical/tables.md \
         paper/exp1_runs.csv paper/exp2_points.csv paper/results.json paper/tables.md results.json tables.md; do
  [ -s "b/$f" ] || fail "--form both: b/$f missing"
done
json b/results.json "d['forms'] == ['canonical', 'paper'] and d['canonical']['form'] == 'canonical' and d['paper']['form'] == 'paper'"
json b/results.json "d['paper']['experiment2']['form'] == 'paper' and d['paper']['robot_rotation'] == 'paper'"
json b/paper/results.json "[r['q'] for r in d['experiment1']['records']] == [r['q'] for r in json.load(open('p/results.json'))['experiment1']['records']]"
json b/canonical/results.json "[r['q'] for r in d['experiment2']['records']] == [r['q'] for r in json.load(open('c/results.json'))['experiment2']['records']]"
grep -q '^## Table 2: target' b/tables.md || fail "b/tables.md: no side-by-side Table 2"
grep -q '^| abc | 30.01 | 0.04976 |' b/tables.md || fail "b/tables.md: no paper numbers beside abc"
[ "$(grep -c '^| \(abc\|ba\|pso\) |' b/tables.md)" -eq 6 ] || fail "b/tables.md: not one row per solver and table"
cmp -s b.txt b/tables.md || fail "--form both: stdout is not the side-by-side tables.md"

# Bad values: exit 2, one line, nothing written.
refused "paper_experiments: error: --form: must be canonical, paper or both (got 'papr')" \
  "$EXP" --form papr --out-dir bad --quiet --no-figures
refused "--param update: --form paper sets abc's update" \
  "$EXP" --form paper --solvers abc --param update=karaboga --out-dir bad --quiet --no-figures
refused "--param frequency: --form both sets ba's frequency" \
  "$EXP" --form both --solvers ba --param frequency=yang --out-dir bad --quiet --no-figures
[ ! -e bad ] || fail "a refused run made bad/"
echo "check_forms: all passed"
