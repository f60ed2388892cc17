"""What every plotting script shares: interruption and atomic PNG output (standard library only).

Import it and call install() before numpy and matplotlib, so that a Ctrl-C during those slow
imports is handled too.

The contract with the programs that run the scripts (plan_scene, paper_experiments, ...):
  - SIGINT (Ctrl-C) exits 130 and SIGTERM 143 (128 + the signal), after removing the
    temporary file being written, with at most one line on stderr and no traceback;
  - a PNG is rendered into a temporary file beside its target, named
    .<target name>.tmp.<pid>.<random> (the C++ outputs' pattern), and renamed over the target
    only when complete: an interrupted or failed draw leaves no partial file and keeps the
    file that was there before; a temporary of the same target whose process is gone (SIGKILL
    cannot be handled) is removed by the next write;
  - a signal the parent set to be ignored stays ignored (nohup, a background job);
  - a target that is a directory, a device, a FIFO or in a directory that cannot be written is
    refused before anything is drawn; a symbolic link is written through (to what it names).
A caller treats exit 130/143, or death by a signal, as "interrupted" (and exits 130 itself).
"""

import argparse
import json
import os
import signal
import stat
import sys
import tempfile

_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_state = {"prog": "plot", "temporaries": set(), "target": None}


def _say(line):
    try:
        sys.stderr.write(line + "\n")
        sys.stderr.flush()
    except (OSError, ValueError):  # stderr closed or a broken pipe: exit quietly all the same
        pass


def _on_signal(signum, frame):
    # Exit from the handler itself: no exception can be caught and swallowed on the way up, and
    # nothing is left to unwind (the figure is not written either way).
    for s in _STOP_SIGNALS:
        signal.signal(s, signal.SIG_IGN)
    for tmp in list(_state["temporaries"]):
        try:
            os.unlink(tmp)
        except OSError:
            pass
    target = _state["target"]
    name = signal.Signals(signum).name
    _say(f"{_state['prog']}: interrupted ({name})" + (f"; {target} not written" if target else ""))
    os._exit(128 + signum)


def fail(message, code=1):
    """One line `PROG: error: message` on stderr (PROG as given to install()), then exit `code`."""
    print(f"{_state['prog']}: error: {message}", file=sys.stderr)
    sys.exit(code)


def require_matplotlib():
    """Selects matplotlib's Agg backend; exits 3 with one line when matplotlib or numpy is missing
    (the figure scripts' exit code for a missing dependency)."""
    try:
        import numpy  # noqa: F401
        import matplotlib
    except ImportError as exc:
        fail(f"matplotlib and numpy are needed ({exc}); on Debian: apt install python3-matplotlib, "
             "and run with /usr/bin/python3", 3)
    matplotlib.use("Agg")


def install(prog):
    """Handle SIGINT and SIGTERM as above (unless inherited as ignored)."""
    _state["prog"] = prog
    for s in _STOP_SIGNALS:
        if signal.getsignal(s) != signal.SIG_IGN:
            signal.signal(s, _on_signal)


def _blocked():
    """Context: the stop signals held back, so that creating (or renaming) a temporary and
    recording it happen together; a pending signal is handled when they are let through."""

    class Block:
        def __enter__(self):
            self.old = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)

        def __exit__(self, *exc):
            signal.pthread_sigmask(signal.SIG_SETMASK, self.old)
            return False

    return Block()


class TargetError(OSError):
    """A path a figure cannot be written to; str() says why."""


def check_target(path):
    """The file to write for `path` (a symbolic link followed), checked before any work.
    Raises TargetError naming the reason."""
    real = os.path.realpath(path)
    try:
        st = os.stat(real)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise TargetError(f"{path}: {exc.strerror}") from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise TargetError(f"{path}: it is a directory")
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise TargetError(f"{path}: not a regular file (a device, FIFO or socket is never replaced)")
    parent = os.path.dirname(real)
    while not os.path.lexists(parent):  # created by save_png
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        raise TargetError(f"{path}: {parent} is not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise TargetError(f"{path}: no permission to write in {parent}")
    return real


def _remove_stale(directory, name):
    """Temporaries of `name` left by a process that no longer exists (SIGKILL, a power cut)."""
    prefix = f".{name}.tmp."
    try:
        entries = [e for e in os.listdir(directory) if e.startswith(prefix)]
    except OSError:
        return
    for entry in entries:
        pid = entry[len(prefix):].split(".", 1)[0]
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            os.kill(int(pid), 0)
            continue  # alive (or another user's): not ours to touch
        except ProcessLookupError:
            pass
        except OSError:
            continue
        try:
            os.unlink(os.path.join(directory, entry))
        except OSError:
            pass


def save_png(fig, path, **savefig_args):
    """fig.savefig(path) atomically. Raises OSError (TargetError for a bad target, and whatever
    savefig raises) with the temporary removed and the previous file at path untouched."""
    path = check_target(path)
    directory = os.path.dirname(path)
    os.makedirs(directory, exist_ok=True)
    _remove_stale(directory, os.path.basename(path))
    _state["target"] = path
    with _blocked():
        fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.tmp.{os.getpid()}.", dir=directory)
        _state["temporaries"].add(tmp)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)  # mkstemp makes it 0600; a figure gets the usual permissions
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format="png", **savefig_args)
        with _blocked():
            os.replace(tmp, path)
            _state["temporaries"].discard(tmp)
            _state["target"] = None
    except BaseException:
        with _blocked():
            try:
                os.unlink(tmp)
            except OSError:
                pass
            _state["temporaries"].discard(tmp)
            _state["target"] = None
        raise


def bench_figure_args(description):
    """The command line of the scripts that draw arcik_bench's JSON (RESULTS.json OUT.png
    [--quiet]); OUT.png is checked before any work (exit 1 with one line when it cannot be
    written)."""
    parser = argparse.ArgumentParser(prog=_state["prog"], description=description)
    parser.add_argument("results", help="the JSON written by arcik_bench --json")
    parser.add_argument("out", help="the PNG to write")
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")
    args = parser.parse_args()
    try:
        check_target(args.out)
    except OSError as e:
        fail(f"cannot write {e}")
    return args


def write_png(fig, path, quiet=False, dpi=130):
    """save_png, with a failure as one line and exit 1, and `PROG: wrote PATH` unless quiet."""
    try:
        save_png(fig, path, dpi=dpi)
    except TargetError as e:
        fail(f"cannot write {e}")
    except OSError as e:
        fail(f"cannot write {path}: {e}")
    if not quiet:
        print(f"{_state['prog']}: wrote {path}")


def finish_bench_figure(fig, data, args):
    """The bench figures' title (machine, date, a smoke run marked), layout and atomic write."""
    note = " (smoke run: too few samples for conclusions)" if data.get("smoke") else ""
    fig.suptitle(f"arcik_bench, {data.get('machine', '?')}, {data.get('date', '?')}{note}", fontsize=10)
    fig.tight_layout()
    write_png(fig, args.out, args.quiet)


def load_json(path):
    """The parsed JSON file at path; one line and exit 1 when it cannot be read or parsed."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")
