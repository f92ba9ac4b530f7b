"""Shared fixtures. ctest sets PYTHONPATH (build/python), GAITLAB_BINARY and GAITLAB_SOURCE_DIR;
run by hand from the source root: PYTHONPATH=build/python /usr/bin/python3 -m pytest python/tests
"""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("GAITLAB_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("GAITLAB_BINARY", SOURCE_DIR / "build" / "gaitlab"))


@pytest.fixture
def cli():
    """Runs the gaitlab CLI; returns the CompletedProcess (text)."""
    def run(*args, check=True):
        proc = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True)
        if check and proc.returncode != 0:
            raise AssertionError(f"gaitlab {' '.join(map(str, args))} exited {proc.returncode}: "
                                 f"{proc.stderr}")
        return proc
    return run


@pytest.fixture
def source_dir():
    return SOURCE_DIR
