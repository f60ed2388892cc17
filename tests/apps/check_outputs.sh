#!/usr/bin/env bash
# check_outputs.sh BIN SOURCE DIR: outputs of every program (docs/errors.md E30-E37).
#   E30 an output that must not be replaced (device, FIFO, socket, symlink, an input, another output)
#   E31 an output that cannot be written (directory, under a file, read-only) - refused before any work
#   E32 stale temporaries of killed runs are removed on the next run
#   E33 Ctrl-C / SIGTERM while a figure is drawn: exit 130 / 143, one line, no partial PNG
#   E34 invalid UTF-8 (a Latin-1 scene file name) still gives valid JSON
#   E35 integers on the command line: refused, never wrapped or clamped
#   E36 seconds on the command line (--time-limit 1e18, nan, 1e-400): refused, not the opposite
#   E37 --runs beyond the documented maximum refused; --records summary|runs|full
# BIN holds the programs (plan_scene, paper_experiments, confined_experiment,
# trajectory_experiment, arcik_bench).
set -u
set -m  # background jobs keep SIGINT (see check_interrupt.sh)
BIN=$1 SOURCE=$2 DIR=$3
PY=/usr/bin/python3
[ -x $PY ] || PY=python3
rm -rf "$DIR" && mkdir -p "$DIR"
cd "$DIR" || exit 1
fail() { echo "check_outputs: FAILED: $*" >&2; exit 1; }
TINY=$SOURCE/tests/scenes/outputs/tiny.yaml
SHAPES=$SOURCE/scenes/example_all_shapes.yaml        # has a mesh (meshes/cube20.stl)
CONFINED=$SOURCE/scenes/paper_confined.yaml           # has a planning section
cp -r "$SOURCE/tests/apps/fake_plot" "$DIR/fake_plot"
export ARCIK_SCRIPTS_DIR=$DIR/fake_plot  # a slow fake plotter (a copy), never the real one

# refused PROGRAM ARGS...: exit 2 within 8 s (the work refused would take minutes), exactly one "<program>: error: " line, no stdout.
refused() {
  local prog=$1; shift
  local start=$(date +%s%N)
  "$BIN/$prog" "$@" >"$DIR/r.out" 2>"$DIR/r.err"; local rc=$?
  local ms=$(( ($(date +%s%N) - start) / 1000000 ))
  [ $rc -eq 2 ] || fail "$prog $*: exit $rc, expected 2; stderr: $(head -c 500 "$DIR/r.err")"
  [ "$(wc -l <"$DIR/r.err")" -eq 1 ] && grep -q "^$prog: error: " "$DIR/r.err" ||
    fail "$prog $*: stderr is not one '$prog: error:' line: $(head -c 500 "$DIR/r.err")"
  [ -s "$DIR/r.out" ] && fail "$prog $*: wrote to stdout"
  [ $ms -le 8000 ] || fail "$prog $*: took $ms ms to refuse (not before the work?)"
  echo "  $prog $* -> 2: $(cat "$DIR/r.err")"
}
no_tmp() { # no temporary of ours (or the fake plotter's PNG) left in $1
  local left
  left=$(find "$1" -name '.*.tmp.*' 2>/dev/null)
  [ -z "$left" ] || fail "temporaries left: $left"
}

echo "E30: outputs that must not be replaced"
mkdir -p w && cp "$TINY" w/scene.yaml && ln w/scene.yaml w/hardlink.yaml
echo keep >w/target.txt && ln -s target.txt w/link.json
mkfifo w/fifo.json
$PY -c "import socket,sys; s=socket.socket(socket.AF_UNIX); s.bind(sys.argv[1])" w/sock.json
cp -r "$SOURCE/scenes/meshes" w/meshes && sed 's#meshes/cube20.stl#meshes/cube20.stl#' "$SHAPES" >w/shapes.yaml
for out in /dev/null /dev/stdout /dev/fd/1 w/fifo.json w/sock.json w/link.json w/scene.yaml ./w/scene.yaml \
           w/hardlink.yaml w/../w/scene.yaml w/nosuch/../scene.yaml; do
  refused plan_scene w/scene.yaml --runs 1000000 --out "$out" --no-figure
done
[ "$(cat w/target.txt)" = keep ] && [ -L w/link.json ] || fail "the symlink or its target changed"
[ -p w/fifo.json ] || fail "the FIFO was replaced"
[ -e w/nosuch ] && fail "w/nosuch/ was created by a refused run"
refused plan_scene w/shapes.yaml --out w/meshes/cube20.stl --no-figure            # a mesh of the scene
ln "$BIN/plan_scene" w/program                                                   # the program itself
refused plan_scene w/scene.yaml --out w/program --no-figure
refused plan_scene w/scene.yaml --out w/r.json --figure "$ARCIK_SCRIPTS_DIR/plot_scene.py"  # its plotter
refused plan_scene w/scene.yaml --out w/r.json --figure w/r.json                 # two outputs, one file
refused plan_scene w/scene.yaml --out w/r.json --figure ./w/../w/r.json
refused plan_scene w/scene.yaml --out w/r.json --figure w/scene.yaml
refused plan_scene w/scene.yaml --out w/r.json --figure /dev/null
cp "$CONFINED" w/confined.yaml
refused plan_scene w/confined.yaml --out w/c.json --figure w/c_trajectory.png    # a derived name
cp "$CONFINED" w/c_trajectory.csv   # the scene is named like the derived trajectory CSV of --out w/c.json
refused plan_scene w/c_trajectory.csv --out w/c.json --no-figure
refused plan_scene w/confined.yaml --out w/confined.yaml.json --figure w/confined.yaml.json
mkdir -p pe && ln -s /dev/null pe/tables.md
refused paper_experiments --runs 10000 --out-dir pe --no-figures --quiet
rm pe/tables.md && mkfifo pe/results.json
refused paper_experiments --runs 10000 --out-dir pe --no-figures --quiet
mkdir -p ce && cp "$TINY" ce/table.md   # the scene itself is named like an output
refused confined_experiment --scene ce/table.md --out-dir ce --runs 1000000 --no-figures --quiet
refused confined_experiment --scene "$TINY" --out-dir /dev/null --no-figures --quiet
mkdir -p te && ln -s elsewhere te/closest.json
refused trajectory_experiment --out-dir te --no-figures --quiet
refused arcik_bench --out b.md --json ./b.md
refused arcik_bench --out /dev/null
refused arcik_bench --json w/link.json
no_tmp "$DIR"

echo "E31: outputs that cannot be written, found before the work"
mkdir -p w/a_dir && echo file >w/a_file
refused plan_scene w/scene.yaml --runs 1000000 --out w/a_dir --no-figure
refused plan_scene w/scene.yaml --runs 1000000 --out w/a_file/x.json --no-figure
refused plan_scene w/scene.yaml --runs 1000000 --out w/r.json --figure w/a_dir
refused plan_scene w/scene.yaml --runs 1000000 --out w/a_dir/ --no-figure
refused plan_scene w/scene.yaml --runs 1000000 --out /proc/arcik_out.json --no-figure
if [ "$(id -u)" -ne 0 ]; then
  mkdir -p w/ro && chmod 555 w/ro
  refused plan_scene w/scene.yaml --runs 1000000 --out w/ro/x.json --no-figure
  chmod 755 w/ro
fi
mkdir -p pe2/results.json
refused paper_experiments --runs 10000 --out-dir pe2 --no-figures --quiet
refused paper_experiments --runs 10000 --out-dir w/a_file --no-figures --quiet
refused confined_experiment --scene "$TINY" --out-dir w/a_file/sub --runs 1000000 --no-figures --quiet
refused trajectory_experiment --out-dir w/a_file --no-figures --quiet
refused arcik_bench --out w/a_dir

echo "E35: integers on the command line"
for v in -1 18446744073709551616 99999999999999999999999 1e3 0x10 " 5" "5 " "" +5 1.5 abc; do
  refused plan_scene w/scene.yaml --seed "$v" --no-figure --out w/n.json
  refused arcik_bench --seed "$v" --smoke
  refused paper_experiments --seed "$v" --out-dir pe3 --no-figures --quiet
  refused confined_experiment --scene "$TINY" --seed "$v" --out-dir ce3 --no-figures --quiet
done
for v in -1 0 4294967297 1e3 0x10 " 5" 2147483648; do
  refused plan_scene w/scene.yaml --runs "$v" --no-figure --out w/n.json
  for opt in --runs --points --runs-per-point --population --iterations; do
    refused paper_experiments $opt "$v" --out-dir pe3 --no-figures --quiet
  done
  refused confined_experiment --scene "$TINY" --runs "$v" --out-dir ce3 --no-figures --quiet
  refused trajectory_experiment --seeds "$v" --out-dir te3 --no-figures --quiet
done
echo "E36: seconds on the command line"
for v in 1e18 1e308 inf nan -1 -0.5 1e-400 " 1" "2s" ""; do
  refused plan_scene w/scene.yaml --time-limit "$v" --no-figure --out w/n.json
done
[ -e w/n.json ] || [ -e pe3 ] || [ -e ce3 ] || [ -e te3 ] && fail "a refused run wrote something"
# The largest valid values run (and a 1e9 s limit is no early stop).
"$BIN/plan_scene" w/scene.yaml --seed 18446744073709551615 --time-limit 1e9 --runs 3 --no-figure --quiet \
  --out w/max.json; rc=$?
[ $rc -eq 0 ] || [ $rc -eq 3 ] || fail "--seed 2^64-1 --time-limit 1e9: exit $rc"
$PY -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['seed']==18446744073709551615 and not j['interrupted'] and len(j['runs'])==3" w/max.json ||
  fail "--seed 2^64-1: wrong result"

echo "E37: --runs limits and --records"
refused plan_scene w/scene.yaml --runs 1000000000 --no-figure --out w/n.json
refused plan_scene w/scene.yaml --runs 1000001 --no-figure --out w/n.json
refused confined_experiment --scene "$TINY" --runs 1000000000 --out-dir ce3 --no-figures --quiet
refused paper_experiments --runs 1000000000 --out-dir pe3 --no-figures --quiet
refused paper_experiments --points 1000 --runs-per-point 1000 --out-dir pe3 --no-figures --quiet
refused paper_experiments --runs 10001 --out-dir pe3 --no-figures --quiet
refused plan_scene w/scene.yaml --records everything --no-figure --out w/n.json
check_records() { # file level runs backbones
  $PY - "$@" <<'EOF' || fail "records: $*"
import json, sys
f, level, n, backbones = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
j = json.load(open(f, encoding="utf-8"))
runs = j["runs"]
assert j["records"] == level, j["records"]
assert j["summary"]["runs"] == n, j["summary"]["runs"]
assert len(runs) == (0 if level == "summary" else n), len(runs)
assert sum("backbone" in r for r in runs) == backbones, sum("backbone" in r for r in runs)
assert j["best"] is not None and len(j["best"]["backbone"]) > 1
if runs:
    assert any(r["run"] == j["best"]["run"] and "backbone" in r for r in runs)
EOF
}
"$BIN/plan_scene" w/scene.yaml --runs 1001 --no-figure --quiet --out w/default.json; check_records w/default.json runs 1001 1
"$BIN/plan_scene" w/scene.yaml --runs 1000 --no-figure --quiet --out w/default1000.json; check_records w/default1000.json full 1000 1000
"$BIN/plan_scene" w/scene.yaml --runs 5 --records summary --no-figure --quiet --out w/summary.json; check_records w/summary.json summary 5 0
"$BIN/plan_scene" w/scene.yaml --runs 5 --records runs --no-figure --quiet --out w/runs.json; check_records w/runs.json runs 5 1
"$BIN/plan_scene" w/scene.yaml --runs 5 --records full --no-figure --quiet --out w/full.json; check_records w/full.json full 5 5
"$BIN/confined_experiment" --scene "$TINY" --runs 3 --records summary --out-dir ce4 --no-figures --quiet
[ $? -le 3 ] || fail "confined_experiment --records summary"
check_records ce4/pso_penalty.json summary 3 0

echo "E34: a Latin-1 scene file name gives valid UTF-8 JSON"
LATIN=$'w/sc\xe9ne_\xff.yaml'
cp "$TINY" "$LATIN"
"$BIN/plan_scene" "$LATIN" --runs 2 --no-figure --quiet --out w/latin.json; rc=$?
[ $rc -eq 0 ] || [ $rc -eq 3 ] || fail "Latin-1 scene name: exit $rc"
$PY -c "import json,sys; j=json.load(open(sys.argv[1], encoding='utf-8', errors='strict')); assert '\ufffd' in j['scene'] and '\ufffd' in j['command_line'], j['scene']" w/latin.json ||
  fail "Latin-1 scene name: the JSON is not valid UTF-8 with U+FFFD"
"$BIN/confined_experiment" --scene "$LATIN" --runs 2 --out-dir ce5 --no-figures --quiet; rc=$?
[ $rc -le 3 ] && $PY -c "import json,sys; json.load(open(sys.argv[1], encoding='utf-8', errors='strict'))" ce5/pso_penalty.json ||
  fail "confined_experiment with a Latin-1 scene name: exit $rc"

echo "E32: stale temporaries of killed runs"
host=$(hostname | tr -cd 'A-Za-z0-9_-' | cut -c1-32)
sleep 0 & dead=$!; wait $dead
mkdir -p st
head -c 1000000 /dev/zero >"st/.r.json.tmp.$dead@$host.1a2b.3c4d.0"      # a killed run of ours
head -c 10 /dev/zero >"st/.r.json.tmp.$dead.1a2b.3c4d.7"                # an older version's name
head -c 10 /dev/zero >"st/.r.png.tmp.$dead@$host.1a2b.3c4d.0.png"       # a killed figure
head -c 10 /dev/zero >"st/.r.json.tmp.$$@$host.1a2b.3c4d.0"             # alive (this shell): kept
head -c 10 /dev/zero >"st/.r.json.tmp.$dead@otherhost.1a2b.3c4d.0"      # another host's: kept
head -c 10 /dev/zero >"st/.r.json.tmp.notours"                          # not our pattern: kept
head -c 10 /dev/zero >"st/.other.json.tmp.$dead@$host.1a2b.3c4d.0"      # another output's: kept
"$BIN/plan_scene" w/scene.yaml --runs 2 --quiet --out st/r.json --figure st/r.png; rc=$?
[ $rc -eq 0 ] || [ $rc -eq 3 ] || fail "stale temporaries: exit $rc"
[ -e "st/.r.json.tmp.$dead@$host.1a2b.3c4d.0" ] && fail "a stale temporary of a dead pid was kept"
[ -e "st/.r.json.tmp.$dead.1a2b.3c4d.7" ] && fail "a stale temporary (old name) was kept"
[ -e "st/.r.png.tmp.$dead@$host.1a2b.3c4d.0.png" ] && fail "a stale figure temporary was kept"
for keep in ".r.json.tmp.$$@$host.1a2b.3c4d.0" ".r.json.tmp.$dead@otherhost.1a2b.3c4d.0" .r.json.tmp.notours \
            ".other.json.tmp.$dead@$host.1a2b.3c4d.0"; do
  [ -e "st/$keep" ] || fail "st/$keep was removed"
done
# A real SIGKILL: killed while the (fake, slow) figure is drawn, its temporary PNG stays; the next
# run removes it.
rm -f st/.*
FAKE_PLOT_READY=$DIR/ready "$BIN/plan_scene" w/scene.yaml --runs 2 --quiet --out st/k.json --figure st/k.png &
pid=$!
for _ in $(seq 200); do [ -e "$DIR/ready" ] && break; sleep 0.05; done
[ -e "$DIR/ready" ] || fail "the fake plotter did not start"
kill -KILL $pid; wait $pid 2>/dev/null
kill -KILL "$(cat "$DIR/ready")" 2>/dev/null; rm -f "$DIR/ready"
ls -a st | grep -q '^\.k\.png\.tmp\.' || fail "no temporary after SIGKILL (the test needs one)"
FAKE_PLOT_MODE=fast "$BIN/plan_scene" w/scene.yaml --runs 2 --quiet --out st/k.json --figure st/k.png; rc=$?
[ $rc -eq 0 ] || [ $rc -eq 3 ] || fail "after SIGKILL: exit $rc"
no_tmp st
[ -s st/k.png ] || fail "the fake figure was not renamed into place"

echo "E33: a stop request while the figure is drawn"
# figure_stop PROGRAM-ARGS... : sends $SIG to $TARGET (parent or child) once the fake plotter runs.
figure_stop() {
  local want=$1 target=$2; shift 2
  rm -f "$DIR/ready"
  FAKE_PLOT_READY=$DIR/ready "$@" >"$DIR/f.out" 2>"$DIR/f.err" &
  local pid=$!
  for _ in $(seq 300); do [ -e "$DIR/ready" ] && break; sleep 0.05; done
  [ -e "$DIR/ready" ] || { kill -KILL $pid; fail "$*: the fake plotter did not start: $(cat "$DIR/f.err")"; }
  local child; child=$(cat "$DIR/ready")
  local start=$(date +%s)
  if [ "$target" = child ]; then kill -$SIG "$child"; else kill -$SIG $pid; fi
  wait $pid; local rc=$?
  local took=$(( $(date +%s) - start ))
  kill -KILL "$child" 2>/dev/null
  [ $rc -eq $want ] || fail "$* (SIG$SIG to the $target, mode ${FAKE_PLOT_MODE:-default}): exit $rc, expected $want; $(cat "$DIR/f.err")"
  [ $took -le 10 ] || fail "$*: took $took s to stop"
  grep -q "interrupted (SIG" "$DIR/f.err" || fail "$*: no 'interrupted' line: $(cat "$DIR/f.err")"
  grep -q Traceback "$DIR/f.err" && fail "$*: a traceback on stderr"
  echo "  SIG$SIG to the $target (${FAKE_PLOT_MODE:-default}) -> $rc: $(grep interrupted "$DIR/f.err")"
}
mkdir -p fig && echo old >fig/kept.png
for mode in default ignore exit130; do
  for target in parent child; do
    [ $mode = ignore ] && [ $target = child ] && continue  # an ignoring child would only be killed by us
    SIG=INT FAKE_PLOT_MODE=$mode figure_stop 130 $target "$BIN/plan_scene" w/scene.yaml --runs 2 --quiet --out fig/r.json --figure fig/kept.png
    [ "$(cat fig/kept.png)" = old ] || fail "the previous figure was replaced by a partial one"
    no_tmp fig
  done
done
SIG=TERM FAKE_PLOT_MODE=default figure_stop 143 parent "$BIN/plan_scene" w/scene.yaml --runs 2 --quiet --out fig/r.json --figure fig/new.png
[ -e fig/new.png ] && fail "a partial figure was left"
no_tmp fig
SIG=INT FAKE_PLOT_MODE=default figure_stop 130 parent "$BIN/plan_scene" "$CONFINED" --runs 1 --quiet --out fig/c.json --figure fig/c.png
ls fig | grep -q '^c.*png$' && fail "a partial trajectory figure was left: $(ls fig)"
no_tmp fig
SIG=INT FAKE_PLOT_MODE=default figure_stop 130 parent "$BIN/confined_experiment" --scene "$TINY" --runs 1 --quiet --out-dir fig/ce
ls fig/ce | grep -q 'png$' && fail "confined_experiment left a figure: $(ls fig/ce)"
no_tmp fig
SIG=INT FAKE_PLOT_MODE=exit130 figure_stop 130 child "$BIN/trajectory_experiment" --seeds 1 --quiet --out-dir fig/te
no_tmp fig
SIG=TERM FAKE_PLOT_MODE=ignore figure_stop 143 parent "$BIN/paper_experiments" --runs 1 --points 1 --solvers pso --no-warm-up --quiet --out-dir fig/pe
echo "check_outputs: all passed"
