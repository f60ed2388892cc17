"""A slow stand-in for scripts/plot_experiments.py (tests/apps/check_outputs.sh): touches
$FAKE_PLOT_READY and sleeps; FAKE_PLOT_MODE as in plot_scene.py here (it writes no figure)."""
import os
import signal
import sys
import time

mode = os.environ.get("FAKE_PLOT_MODE", "default")
if mode == "ignore":
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
elif mode == "exit130":
    signal.signal(signal.SIGINT, lambda *_: sys.exit(130))
ready = os.environ.get("FAKE_PLOT_READY")
if ready:
    with open(ready, "w") as f:
        f.write(str(os.getpid()))
if mode != "fast":
    time.sleep(60)
