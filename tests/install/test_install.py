#!/usr/bin/env python3
"""Tests of `cmake --install` (cmake/install.cmake) and of the installed gaitlab, standard library
only. Each test installs the build into its own prefix under GAITLAB_BUILD_DIR/install-tests/
(fixed paths, so ccache hits the consumer's compile on the next run; removed when the test
passes, kept for a look when it fails).

RelocatedInstall: the prefix is copied and the original removed, so the copied binary can read
neither the prefix it was installed to nor, unless core/paths.cpp is wrong, the source tree: it
must report its own share/gaitlab, walk and optimise exactly as the build-tree binary does, and
follow edits to (and removals from) its own copy of the data, which the source tree does not
have. GAITLAB_DATA overrides it; one without gaitlab's data is exit 2.

Consumer: examples/cpp_problem configured with find_package(gaitlab) against the prefix, built
and run; its NSGA-II front is checked against the problem's known front, and its output must not
depend on the thread count.

Run: GAITLAB_BUILD_DIR=build GAITLAB_SOURCE_DIR=. python3 tests/install/test_install.py [CLASS]
"""
import json
import os
import re
import shutil
import subprocess
import sys
import unittest

SOURCE = os.path.abspath(os.environ.get("GAITLAB_SOURCE_DIR") or
                         os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.path.abspath(os.environ.get("GAITLAB_BUILD_DIR") or os.path.join(SOURCE, "build"))
CMAKE = os.environ.get("CMAKE_COMMAND") or "cmake"
BUILD_BINARY = os.environ.get("GAITLAB_BINARY") or os.path.join(BUILD, "gaitlab")


def execute(cmd, env=None, cwd=None, timeout=300):
    full = dict(os.environ)
    full.pop("GAITLAB_DATA", None)  # each test says what it wants
    full.update(env or {})
    return subprocess.run(cmd, capture_output=True, text=True, env=full, cwd=cwd, timeout=timeout)


def check(test, result, what):
    test.assertEqual(result.returncode, 0, "%s failed:\n%s\n%s" % (what, result.stdout,
                                                                   result.stderr))
    return result.stdout


class InstallTest(unittest.TestCase):
    """A fresh folder per test class, GAITLAB_BUILD_DIR/install-tests/<class>."""

    @classmethod
    def setUpClass(cls):
        cls.dir = os.path.join(BUILD, "install-tests", cls.__name__)
        shutil.rmtree(cls.dir, ignore_errors=True)
        os.makedirs(cls.dir)
        cls.failed = False

    @classmethod
    def tearDownClass(cls):
        if not cls.failed:
            shutil.rmtree(cls.dir, ignore_errors=True)

    def run(self, result=None):  # unittest's hook: remember a failure so the folder is kept
        result = super().run(result)
        if result is not None and (result.failures or result.errors):
            type(self).failed = True
        return result

    def install(self, name):
        prefix = os.path.join(self.dir, name)
        check(self, execute([CMAKE, "--install", BUILD, "--prefix", prefix]), "cmake --install")
        return prefix


class RelocatedInstall(InstallTest):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        first = os.path.join(cls.dir, "first")
        r = execute([CMAKE, "--install", BUILD, "--prefix", first])
        if r.returncode != 0:
            raise AssertionError("cmake --install failed:\n" + r.stdout + r.stderr)
        cls.prefix = os.path.join(cls.dir, "moved")
        shutil.copytree(first, cls.prefix, symlinks=True)
        shutil.rmtree(first)
        cls.binary = os.path.join(cls.prefix, "bin", "gaitlab")
        cls.data = os.path.join(cls.prefix, "share", "gaitlab")

    def gaitlab(self, *args, env=None):
        return execute([self.binary] + list(args), env=env, cwd=self.dir)

    def test_layout(self):
        for f in ["bin/gaitlab", "lib/libgaitlab.a", "include/gaitlab/core/problem.hpp",
                  "include/gaitlab/optimisers/nsga2.hpp", "include/gaitlab/robots/steve/walk.hpp",
                  "lib/cmake/gaitlab/gaitlabConfig.cmake",
                  "lib/cmake/gaitlab/gaitlabConfigVersion.cmake",
                  "lib/cmake/gaitlab/gaitlabTargets.cmake",
                  "share/gaitlab/robots/steve/steve.urdf",
                  "share/gaitlab/robots/steve/gaits/basic.toml",
                  "share/gaitlab/robots/steve/gaits/tripod.toml",
                  "share/gaitlab/robots/steve/spaces/basic.toml",
                  "share/gaitlab/robots/steve/spaces/tripod.toml",
                  "share/gaitlab/data/reference/thesis_table.csv",
                  "share/gaitlab/data/reference/deb2002.csv",
                  "share/gaitlab/tools/plot_front.py"]:
            self.assertTrue(os.path.isfile(os.path.join(self.prefix, f)), f)
        # Every public header of the tree, in the tree's layout, and nothing of the sources.
        for folder in ["core", "analysis", "robots/steve", "objectives", "optimisers", "benchmarks",
                       "driver", "studies"]:
            want = sorted(f for f in os.listdir(os.path.join(SOURCE, folder)) if f.endswith(".hpp"))
            got = sorted(os.listdir(os.path.join(self.prefix, "include", "gaitlab", folder)))
            self.assertEqual(got, want, folder)

    def test_reports_its_own_data(self):
        info = json.loads(check(self, self.gaitlab("info", "--json"), "info"))
        self.assertEqual(info["data_dir"], self.data)
        self.assertEqual(info["data_found_by"], "next to the executable")
        self.assertEqual(info["urdf"], os.path.join(self.data, "robots/steve/steve.urdf"))
        build = json.loads(check(self, execute([BUILD_BINARY, "info", "--json"]), "build info"))
        self.assertEqual(build["data_found_by"], "source tree")
        self.assertEqual(build["data_dir"], SOURCE)
        self.assertEqual(info["legs"], build["legs"])
        self.assertEqual(info["masses_kg"], build["masses_kg"])

    def test_walk_reads_its_own_preset(self):
        args = ["walk", "--gait", "basic", "--seconds", "1", "--json"]
        installed = check(self, self.gaitlab(*args), "installed walk")
        self.assertEqual(installed, check(self, execute([BUILD_BINARY] + args), "build walk"))
        # The copy's preset, edited: the source tree has no such preset, so only a binary that
        # reads its own share/gaitlab walks at 0.03 m/s.
        preset = os.path.join(self.data, "robots/steve/gaits/basic.toml")
        with open(preset) as f:
            text = f.read()
        edited, n = re.subn(r"(?m)^speed = 0\.05 ", "speed = 0.03 ", text)
        self.assertEqual(n, 1, "the basic preset's speed line changed; update this test")
        try:
            with open(preset, "w") as f:
                f.write(edited)
            slow = check(self, self.gaitlab(*args), "walk on the edited preset")
        finally:
            with open(preset, "w") as f:
                f.write(text)
        self.assertNotEqual(slow, installed)
        self.assertEqual(slow, check(self, execute([BUILD_BINARY] + args + ["--speed", "0.03"]),
                                     "build walk --speed 0.03"))

    def test_optimise_on_a_shipped_space(self):
        args = ["optimise", "--optimiser", "nsga2", "--gait", "basic", "--population", "4",
                "--generations", "1", "--seed", "3", "--threads", "2"]
        check(self, self.gaitlab(*args, "--out", "installed_run"), "installed optimise")
        check(self, execute([BUILD_BINARY] + args + ["--out", os.path.join(self.dir, "build_run")]),
              "build optimise")
        for f in ["front.csv", "best.toml", "checkpoint/population.csv"]:
            with open(os.path.join(self.dir, "installed_run", f), "rb") as a, \
                    open(os.path.join(self.dir, "build_run", f), "rb") as b:
                self.assertEqual(a.read(), b.read(), f)
        # Without its own space file the copy must fail on that file, not fall back to the tree's.
        space = os.path.join(self.data, "robots/steve/spaces/basic.toml")
        moved = space + ".away"
        os.rename(space, moved)
        try:
            r = self.gaitlab(*args, "--out", "no_space_run")
        finally:
            os.rename(moved, space)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
        self.assertIn(space, r.stderr)

    def test_gaitlab_data_overrides(self):
        other = os.path.join(self.dir, "other_data")
        shutil.copytree(self.data, other)
        info = json.loads(check(self, self.gaitlab("info", "--json",
                                                   env={"GAITLAB_DATA": other + "/"}),
                                "info with GAITLAB_DATA"))
        self.assertEqual(info["data_dir"], other)
        self.assertEqual(info["data_found_by"], "GAITLAB_DATA")
        self.assertEqual(info["urdf"], os.path.join(other, "robots/steve/steve.urdf"))

        empty = os.path.join(self.dir, "empty")
        os.makedirs(empty)
        r = self.gaitlab("walk", "--seconds", "1", env={"GAITLAB_DATA": empty})
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
        self.assertIn("GAITLAB_DATA=" + empty, r.stderr)
        self.assertEqual(r.stdout, "")


class Consumer(InstallTest):
    def test_cpp_problem_example(self):
        prefix = self.install("prefix")
        build = os.path.join(self.dir, "build")
        configure = [CMAKE, "-S", os.path.join(SOURCE, "examples", "cpp_problem"), "-B", build,
                     "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_PREFIX_PATH=" + prefix,
                     # The installed headers compile warning-free in a consumer, too.
                     "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Wpedantic -Werror"]
        if os.environ.get("CXX"):
            configure.append("-DCMAKE_CXX_COMPILER=" + os.environ["CXX"])
        if os.environ.get("GAITLAB_CXX_LAUNCHER"):
            configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=" + os.environ["GAITLAB_CXX_LAUNCHER"])
        check(self, execute(configure), "configuring the consumer")
        check(self, execute([CMAKE, "--build", build]), "building the consumer")
        program = os.path.join(build, "cpp_problem")

        out = check(self, execute([program, "1"]), "cpp_problem 1")
        values = dict(line.split(" ", 1) for line in out.splitlines()[1:])
        self.assertIn("nsga2 population 40, 60 generations", out.splitlines()[0])
        self.assertEqual(int(values["evaluations"]), 40 + 60 * 40)
        front = int(values["front_size"])
        self.assertTrue(2 <= front <= 40, front)
        hv, true_hv = float(values["hypervolume"]), float(values["true_front_hypervolume"])
        self.assertAlmostEqual(true_hv, 4.4 * 4.4 - 8.0 / 3.0, places=12)
        # No finite set beats the true front; 40 points on it cover at most about 99.2% of its
        # hypervolume, and 40 uniform random points about 65% at best (20 draws).
        self.assertLess(hv, true_hv)
        self.assertGreater(hv / true_hv, 0.98)

        # Same seed, any thread count: bit-identical output (but for the line naming the count).
        out2 = check(self, execute([program, "2"]), "cpp_problem 2")
        self.assertEqual(out.splitlines()[1:], out2.splitlines()[1:])
        self.assertEqual(execute([program, "0"]).returncode, 2)


if __name__ == "__main__":
    unittest.main(verbosity=2)
