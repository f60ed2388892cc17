"""A slow stand-in for scripts/plot_scene.py (tests/apps/check_outputs.sh, ARCIK_SCRIPTS_DIR):
writes a partial PNG to the path it is given, touches $FAKE_PLOT_READY, then sleeps.
FAKE_PLOT_MODE: "default" (Python's own SIGINT handling), "ignore" (ignores SIGINT and
SIGTERM, so the program must kill it), "exit130" (exits 130 on SIGINT), "fast" (finishes)."""
import os
import signal
import sys
import time

out = sys.argv[2]
mode = os.environ.get("FAKE_PLOT_MODE", "default")
if mode == "ignore":
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
elif mode == "exit130":
    signal.signal(signal.SIGINT, lambda *_: sys.exit(130))
with open(out, "wb") as f:
    f.write(b"\x89PNG\r\n\x1a\n partial")
ready = os.environ.get("FAKE_PLOT_READY")
if ready:
    with open(ready, "w") as f:
        f.write(str(os.getpid()))
if mode == "fast":
    sys.exit(0)
time.sleep(60)
