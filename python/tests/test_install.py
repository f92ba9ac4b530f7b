"""`cmake --install` puts the package under PREFIX/lib/python3/dist-packages, and it imports and
runs from there (no build tree on its path)."""
import os
import pathlib
import subprocess
import sys

import pytest

BUILD_DIR = os.environ.get("GAITLAB_BUILD_DIR")


@pytest.mark.skipif(not BUILD_DIR, reason="GAITLAB_BUILD_DIR not set (ctest sets it)")
def test_installed_package_imports_and_runs(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BUILD_DIR, "--prefix", str(prefix), "--component",
                    "python"], check=True, capture_output=True)
    site = prefix / "lib/python3/dist-packages"
    assert (site / "gaitlab/__init__.py").is_file()
    assert list((site / "gaitlab").glob("_gaitlab*.so"))
    env = dict(os.environ, PYTHONPATH=str(site))
    code = ("import gaitlab; print(gaitlab.__file__); "
            "r = gaitlab.optimise('zdt1', 'nsga2', population=8, generations=2); "
            "print(r.evaluations)")
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                       cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    where, evaluations = p.stdout.split()
    assert pathlib.Path(where).resolve().is_relative_to(site.resolve())
    assert evaluations == "24"


@pytest.mark.skipif(not BUILD_DIR, reason="GAITLAB_BUILD_DIR not set (ctest sets it)")
def test_installed_package_reads_the_prefix_data(tmp_path):
    # A whole install; the prefix's basic preset is edited to 0.03 m/s. The installed package,
    # with GAITLAB_DATA unset, must walk that preset: the same record as the build tree's walk
    # at --speed 0.03, so its data came from PREFIX/share/gaitlab, not the source tree.
    import re
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BUILD_DIR, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    preset = prefix / "share/gaitlab/robots/steve/gaits/basic.toml"
    text, n = re.subn(r"(?m)^speed = 0\.05 ", "speed = 0.03 ", preset.read_text())
    assert n == 1, "the basic preset's speed line changed; update this test"
    preset.write_text(text)
    env = {k: v for k, v in os.environ.items() if k != "GAITLAB_DATA"}
    env["PYTHONPATH"] = str(prefix / "lib/python3/dist-packages")
    code = "import gaitlab, json; print(json.dumps(gaitlab.walk(gait='basic', seconds=1)))"
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                       cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    import gaitlab
    assert p.stdout.strip() == __import__("json").dumps(
        gaitlab.walk(gait="basic", speed=0.03, seconds=1))
