"""examples/python_*.py and perf/python_overhead.py run (small budgets), so they do not rot."""
import os
import subprocess
import sys


def run(script, *args):
    env = dict(os.environ)
    return subprocess.run([sys.executable, str(script), *map(str, args)], capture_output=True,
                          text=True, env=env)


def test_user_problem_example(tmp_path, source_dir):
    out = tmp_path / "fronts.png"
    p = run(source_dir / "examples/python_user_problem.py", "--evaluations", 600,
            "--population", 20, "--out", out)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = {line.split()[0]: line.split() for line in p.stdout.splitlines()
            if line.split() and line.split()[0] in ("nsga2", "random")}
    assert set(rows) == {"nsga2", "random"}
    hv = {name: float(r[2]) for name, r in rows.items()}
    assert hv["nsga2"] > hv["random"] > 0  # seed 1, 600 evaluations: NSGA-II ahead


def test_user_problem_example_refuses_bad_input(tmp_path, source_dir):
    out = tmp_path / "mine.png"
    out.write_bytes(b"keep")
    p = run(source_dir / "examples/python_user_problem.py", "--evaluations", 40,
            "--population", 20, "--out", out)
    assert p.returncode == 2 and "--out" in p.stderr and len(p.stderr.splitlines()) == 1
    assert out.read_bytes() == b"keep"
    p = run(source_dir / "examples/python_user_problem.py", "--evaluations", 10,
            "--population", 20, "--out", tmp_path / "x.png")
    assert p.returncode == 2 and "--evaluations" in p.stderr
    assert not (tmp_path / "x.png").exists()


def test_overhead_benchmark(source_dir):
    p = run(source_dir / "perf/python_overhead.py", "--generations", 3, "--population", 20,
            "--repeats", 1)
    assert p.returncode == 0, p.stderr
    assert "identical results" in p.stdout and "us/evaluation" in p.stdout
