"""`cmake --install` places the package where the interpreter finds it: <prefix>/<ARCIK_PYTHON_INSTALL_DIR>
(lib/python3/dist-packages on Debian), importable from there alone."""
import os
import subprocess
import sys

from conftest import BUILD_DIR


def test_cmake_install_places_an_importable_package(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(BUILD_DIR), "--prefix", str(prefix), "--component", "python"],
                   check=True, capture_output=True)
    cache = (BUILD_DIR / "CMakeCache.txt").read_text()
    folder = next(l.split("=", 1)[1] for l in cache.splitlines() if l.startswith("ARCIK_PYTHON_INSTALL_DIR:"))
    site = prefix / folder
    assert sorted(p.name.split(".")[0] for p in (site / "arcik").iterdir()) == \
        ["__init__", "_arcik", "_arcik", "py", "workspace", "workspace", "workspace_cli", "workspace_compare", "workspace_page"]
    launcher = prefix / "bin" / "arcik_workspace"
    assert launcher.exists() and os.access(launcher, os.X_OK)
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run([sys.executable, "-c", "import arcik; print(arcik.__file__); print(arcik.dcm_s_cdcr().name)"],
                         env=env, capture_output=True, text=True, check=True, cwd=tmp_path).stdout.split()
    assert out[0].startswith(str(site)) and out[1] == "dcm_s_cdcr"
    bad = subprocess.run([sys.executable, str(launcher), "dcm_s_cdcr", "--spacing", "0"], env=env, capture_output=True,
                         text=True, cwd=tmp_path)
    assert bad.returncode == 2 and "spacing must be positive" in bad.stderr  # the installed launcher runs
    if folder == "lib/python3/dist-packages":  # Debian: the interpreter searches it for /usr/local itself
        paths = subprocess.run([sys.executable, "-c", "import sys; print('\\n'.join(sys.path))"], capture_output=True,
                               text=True, check=True).stdout.split()
        assert "/usr/local/lib/python3/dist-packages" in paths or "/usr/lib/python3/dist-packages" in paths
