#!/usr/bin/env bash
# solver_tables.sh [--check] PLAN_SCENE [DOCS]: the solver parameter tables of docs/solvers.md,
# the lines between its "solver-params:begin" and "solver-params:end" markers, are the output of
# `plan_scene --list-solvers-markdown` (the solver registry's descriptions). Without --check the
# tables are rewritten; with --check the script exits 1 when they differ (ctest docs_solver_tables).
#   scripts/solver_tables.sh build/apps/plan_scene
set -eu
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
plan=${1:?usage: solver_tables.sh [--check] PLAN_SCENE [DOCS]}
docs=${2:-$(dirname "$0")/../docs/solvers.md}
begin='<!-- solver-params:begin'
end='<!-- solver-params:end -->'
grep -q "^$begin" "$docs" && grep -qx -- "$end" "$docs" || { echo "solver_tables: $docs has no solver-params markers" >&2; exit 1; }
tables=$(mktemp) updated=$(mktemp)
trap 'rm -f "$tables" "$updated"' EXIT
"$plan" --list-solvers-markdown >"$tables"
awk -v begin="$begin" -v end="$end" -v tables="$tables" '
  index($0, begin) == 1 { print; print ""; while ((getline line < tables) > 0) print line; skip = 1; next }
  $0 == end { skip = 0 }
  !skip { print }' "$docs" >"$updated"
if [ $check -eq 1 ]; then
  if ! cmp -s "$docs" "$updated"; then
    echo "solver_tables: $docs differs from the solver registry; run scripts/solver_tables.sh $plan" >&2
    diff "$docs" "$updated" >&2 || true
    exit 1
  fi
  echo "solver_tables: $docs agrees with the registry"
else
  cp "$updated" "$docs"
  echo "solver_tables: wrote the tables of $docs"
fi
