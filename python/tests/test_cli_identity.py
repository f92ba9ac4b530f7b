"""gaitlab.optimise and `gaitlab optimise` with the same seed and options write the same files,
byte for byte (history.csv less its wall-time column), and walk() gives `gaitlab walk --json`."""
import json

import pytest

import gaitlab


def without_wall_time(path):
    """history.csv's lines with the elapsed_s column dropped (comments kept as they are)."""
    lines = path.read_text().splitlines()
    out, drop = [], None
    for line in lines:
        if line.startswith("#"):
            out.append(line)
            continue
        cells = line.split(",")
        if drop is None:
            drop = cells.index("elapsed_s")
        out.append(",".join(c for k, c in enumerate(cells) if k != drop))
    assert drop is not None, f"{path}: no header"
    return out


def compare_runs(a, b, files):
    for f in files:
        assert (a / f).read_bytes() == (b / f).read_bytes(), f
    assert without_wall_time(a / "history.csv") == without_wall_time(b / "history.csv")
    history = (a / "history.csv").read_text()
    assert "elapsed_s" in history and len(history.splitlines()) >= 3


@pytest.mark.parametrize("optimiser, population", [
    ("nsga2", 6),  # multi-objective: front.csv, best.toml = its row 0, front/*.toml
    ("ga", 6),     # single objective (fitness): best.toml is the fittest walk
])
def test_gait_run_matches_the_cli(tmp_path, cli, optimiser, population):
    summary = json.loads(cli("optimise", "--optimiser", optimiser, "--gait", "basic",
                             "--population", population, "--generations", 2, "--seed", 3,
                             "--threads", 2, "--out", tmp_path / "cli", "--json").stdout)
    r = gaitlab.optimise("gait-basic", optimiser, population=population, generations=2, seed=3,
                         threads=1, out=tmp_path / "py")
    files = ["front.csv", "best.toml", "checkpoint/population.csv"]
    if optimiser == "nsga2":
        files += [f"front/{k:03d}.toml" for k in range(len(r.front))]
        assert (tmp_path / "cli/front" / f"{len(r.front) - 1:03d}.toml").exists()
        assert not (tmp_path / "cli/front" / f"{len(r.front):03d}.toml").exists()
    compare_runs(tmp_path / "cli", tmp_path / "py", files)
    for key in ("generations", "evaluations", "cache_hits", "stopped_by", "criterion",
                "front_size", "summary"):
        assert getattr(r, key) == summary[key], key
    assert r.best == summary["best"]["individual"]
    assert r.best_value == summary["best"]["value"]
    if optimiser == "nsga2":
        assert r.hypervolume == summary["hypervolume"]["value"]


def test_benchmark_run_with_constraint_matches_the_cli(tmp_path, cli):
    cli("optimise", "--optimiser", "nsga2", "--problem", "zdt1", "--population", 20,
        "--evaluations", 130, "--seed", 9, "--constraint", "f1>=0.2", "--out", tmp_path / "cli")
    r = gaitlab.optimise("zdt1", "nsga2", population=20, evaluations=130, seed=9,
                         constraints=["f1>=0.2"], out=tmp_path / "py")
    assert r.evaluations == 130 and r.stopped_by == "evaluation budget"
    compare_runs(tmp_path / "cli", tmp_path / "py", ["front.csv", "checkpoint/population.csv"])
    assert not (tmp_path / "py/best.toml").exists()  # ZDT points have no point files


def test_nlopt_weighted_sum_matches_the_cli(tmp_path, cli):
    cli("optimise", "--optimiser", "nlopt:LN_BOBYQA", "--problem", "dtlz2:2",
        "--weights", "1,0.5", "--evaluations", 120, "--out", tmp_path / "cli")
    r = gaitlab.optimise(gaitlab.problem("dtlz2", objectives=2), "nlopt:LN_BOBYQA",
                         weights=[1, 0.5], evaluations=120, out=tmp_path / "py")
    assert r.criterion.startswith("weighted sum")
    compare_runs(tmp_path / "cli", tmp_path / "py", ["front.csv", "checkpoint/population.csv"])


def test_settings_match_the_cli_set(tmp_path, cli):
    cli("optimise", "--optimiser", "moead", "--problem", "dtlz2", "--evaluations", 400,
        "--set", "decomposition=pbi", "--set", "theta=2.5", "--set", "neighbours=10",
        "--out", tmp_path / "cli")
    r = gaitlab.optimise("dtlz2", "moead", evaluations=400,
                         settings={"neighbours": 10, "theta": 2.5, "decomposition": "pbi"},
                         out=tmp_path / "py")
    assert r.evaluations == 400
    compare_runs(tmp_path / "cli", tmp_path / "py", ["front.csv", "checkpoint/population.csv"])

    def config(run):  # the stored configuration (state.toml also holds wall times)
        state = (run / "checkpoint/state.toml").read_text().splitlines()
        return [line for line in state if line.startswith("config_text")]
    assert config(tmp_path / "cli") == config(tmp_path / "py")
    assert "decomposition=pbi neighbours=10 theta=2.5" in config(tmp_path / "py")[0]
    assert "theta" in gaitlab.optimiser_settings("moead")
    with pytest.raises(gaitlab.InputError, match="no setting 'thet'"):
        gaitlab.optimise("dtlz2", "moead", settings={"thet": 2}, generations=1)
    with pytest.raises(gaitlab.InputError, match="settings: neighbours"):
        gaitlab.optimise("dtlz2", "moead", settings={"neighbours": True}, generations=1)


def test_experiment_variants_match_the_cli(tmp_path, cli):
    cli("experiment", "--problems", "zdt1,dtlz2:4", "--optimisers", "nsga2,hot",
        "--variant", "hot=nsga2:eta_c=2,p_m=0.2", "--seeds", 2, "--evaluations", 300,
        "--population", 20, "--out", tmp_path / "cli")
    gaitlab.experiment(["zdt1", "dtlz2:4"], ["nsga2", "hot"], seeds=2, evaluations=300,
                       population=20, out=tmp_path / "py",
                       variants={"hot": ("nsga2", {"p_m": 0.2, "eta_c": 2})})
    for f in ("experiment.toml", "history.csv", "summary.csv",
              "runs/dtlz2-4/hot/seed2/front.csv"):
        assert (tmp_path / "cli" / f).read_bytes() == (tmp_path / "py" / f).read_bytes(), f


@pytest.mark.parametrize("kwargs, flags", [
    ({"seconds": 1.0}, ["--seconds", 1]),
    ({"gait": "tripod", "speed": 0.08, "direction": 30.0, "turn": 5.0, "seconds": 1.0},
     ["--gait", "tripod", "--speed", 0.08, "--direction", 30, "--turn", 5, "--seconds", 1]),
])
def test_walk_record_is_the_cli_record(cli, kwargs, flags):
    expected = json.loads(cli("walk", "--json", *flags).stdout)
    got = gaitlab.walk(**kwargs)
    assert list(got) == list(expected)  # same fields, same order
    assert got == expected
    assert got["feasible"] is True and got["forward_m"] > 0


def mujoco_available():
    try:
        gaitlab.walk(seconds=0.01, engine="mujoco")
        return True
    except gaitlab.InputError as e:
        assert "libmujoco-dev" in str(e)
        return False


def test_walk_on_mujoco_is_the_cli_record(cli):
    if not mujoco_available():
        pytest.skip("this build has no MuJoCo")
    expected = json.loads(cli("walk", "--json", "--engine", "mujoco", "--seconds", 1).stdout)
    got = gaitlab.walk(engine="mujoco", seconds=1.0)
    assert got == expected
    assert got["feasible"] is True and got["forward_m"] > 0
    # Another engine, another rollout: not Bullet's figures.
    assert got != gaitlab.walk(seconds=1.0)
    p = gaitlab.problem("gait-basic", engine="mujoco", seconds=1.0)
    assert dict(p.settings)["physics_engine"].startswith("mujoco ")
    with pytest.raises(gaitlab.InputError, match="bullet or mujoco"):
        gaitlab.walk(engine="ode", seconds=0.1)
    with pytest.raises(gaitlab.InputError, match="engine"):
        gaitlab.problem("zdt1", engine="mujoco")


def test_walk_params_that_is_a_folder_is_refused(tmp_path):
    # As the CLI refuses it: a folder is no parameter file (it used to walk the preset).
    with pytest.raises(gaitlab.InputError, match="not a file"):
        gaitlab.walk(params=str(tmp_path), seconds=0.1)


def test_walk_params_file(source_dir, cli):
    tripod = source_dir / "robots/steve/gaits/tripod.toml"
    expected = json.loads(cli("walk", "--json", "--params", tripod, "--seconds", 0.5).stdout)
    assert gaitlab.walk(params=tripod, seconds=0.5) == expected
    with pytest.raises(gaitlab.InputError, match="is a tripod walk but --gait is basic"):
        gaitlab.walk(gait="basic", params=tripod, seconds=0.5)
    with pytest.raises(gaitlab.InputError, match="rotation_path"):
        gaitlab.walk(rotation_path="spiral")
