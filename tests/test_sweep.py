import csv
import json
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

from footfall.cli import main
from footfall.errors import InfeasibleGaitError, ScenarioError
from footfall.scenarios.engine import (
    DaskEngine,
    EngineError,
    ProcessEngine,
    SerialEngine,
    open_engine,
)
from footfall.scenarios.push_envelope import push_envelope
from footfall.scenarios.sweep import (
    SweepResult,
    builtin_sweeps,
    load_sweep,
    normalize_key,
    run_sweep,
)
from footfall.scenarios.walking import WalkingScenario
from footfall.sim import ForceRamp

# 8 point-mass cases of 1.5 s each: a k_xi × mass grid on the stairs of Fig. 5.12.
SMALL_SWEEP = """\
name = "small"
scenario = "point-mass-stairs"
duration = 1.5
metric = "dcm_error_rms_m"

[grid]
"control.dcm_gain" = [2.0, 3.0, 4.0, 6.0]
"model.mass" = [50.0, 70.0]
"""


@pytest.fixture
def small_sweep(tmp_path: Path) -> Path:
    path = tmp_path / "small.toml"
    path.write_text(SMALL_SWEEP)
    return path


@pytest.fixture(scope="module")
def serial(tmp_path_factory: pytest.TempPathFactory) -> SweepResult:
    path = tmp_path_factory.mktemp("serial") / "small.toml"
    path.write_text(SMALL_SWEEP)
    return run_sweep(load_sweep(path))


def _numbers(result: SweepResult) -> list[tuple[int, dict[str, Any] | None]]:
    return [(c.case.index, c.metrics) for c in result.cases]


def test_a_grid_is_every_combination_in_order(small_sweep: Path) -> None:
    sweep = load_sweep(small_sweep)
    assert sweep.keys == ("control.dcm_gain", "model.mass")
    assert [dict(c.overrides) for c in sweep.cases[:3]] == [
        {"control.dcm_gain": 2.0, "model.mass": 50.0},
        {"control.dcm_gain": 2.0, "model.mass": 70.0},
        {"control.dcm_gain": 3.0, "model.mass": 50.0},
    ]
    first = sweep.cases[0].experiment
    assert isinstance(first, WalkingScenario)
    assert first.duration == 1.5
    assert first.parameters.dcm_gain == 2.0
    assert first.parameters.mass == 50.0


def test_serial_and_two_processes_give_identical_numbers(
    small_sweep: Path, serial: SweepResult
) -> None:
    seen: list[int] = []
    with ProcessEngine(2) as engine:
        parallel = run_sweep(load_sweep(small_sweep), engine, lambda c, done, n: seen.append(done))
    assert len(serial.cases) == 8
    assert _numbers(parallel) == _numbers(serial)  # exact: same floats, same order
    assert parallel.rows() == serial.rows()
    assert seen == list(range(1, 9))
    assert not any(c.metrics is None or c.metrics["fell"] for c in serial.cases)


def test_a_local_dask_cluster_gives_identical_numbers(
    small_sweep: Path, serial: SweepResult
) -> None:
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        open_engine(scheduler=cluster.scheduler_address) as engine,
    ):
        assert isinstance(engine, DaskEngine)
        assert "2 worker threads" in engine.description
        on_dask = run_sweep(load_sweep(small_sweep), engine)
    assert _numbers(on_dask) == _numbers(serial)


def test_the_cli_writes_the_table_and_the_figure(
    small_sweep: Path, serial: SweepResult, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["sweep", str(small_sweep), "--workers", "2", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "8 cases of point-mass-stairs on 2 local processes" in printed
    assert printed.count("dcm_error_rms_m = ") == 8  # one line per finished case
    with (out / "sweep.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    assert [float(row["dcm_error_rms_m"]) for row in rows] == [
        row["dcm_error_rms_m"] for row in serial.rows()
    ]
    assert rows[1]["control.dcm_gain"] == "2.0"
    assert rows[1]["model.mass"] == "70.0"
    record = json.loads((out / "sweep.json").read_text())
    assert record["cases"][3]["overrides"] == {"control.dcm_gain": 3.0, "model.mass": 70.0}
    assert (out / "sweep.png").stat().st_size > 10_000
    assert (out / "sweep.parquet").exists() == _has("pyarrow")


def test_parquet_holds_the_same_table(serial: SweepResult, tmp_path: Path) -> None:
    parquet = pytest.importorskip("pyarrow.parquet")
    serial.write(tmp_path)
    assert parquet.read_table(tmp_path / "sweep.parquet").to_pylist() == serial.rows()


def _has(module: str) -> bool:
    try:
        __import__(module)
    except ImportError:
        return False
    return True


def test_a_case_list_with_array_indices_and_robots_refused_for_a_point_mass(
    tmp_path: Path,
) -> None:
    path = tmp_path / "cases.toml"
    path.write_text(
        'scenario = "point-mass-lean"\n'
        "[[case]]\n"
        '"perturbation[0].force" = [0.0, 50.0, 0.0]\n'
        "[[case]]\n"
        '"perturbation.0.end" = 5.0\n'
        '"control.observer_gain" = 20.0\n'
    )
    sweep = load_sweep(path)
    assert sweep.keys == ("perturbation[0].force", "perturbation.0.end", "control.observer_gain")
    first, second = (c.experiment for c in sweep.cases)
    assert isinstance(first, WalkingScenario)
    assert isinstance(second, WalkingScenario)
    ramp, later = first.perturbations[0], second.perturbations[0]
    assert isinstance(ramp, ForceRamp)
    assert isinstance(later, ForceRamp)
    assert list(ramp.force) == [0.0, 50.0, 0.0]
    assert later.end == 5.0
    assert second.parameters.observer_gain == 20.0
    path.write_text(path.read_text().replace("scenario =", 'robots = ["g1"]\nscenario ='))
    with pytest.raises(ScenarioError, match=r"case 0 .*takes no robot"):
        load_sweep(path)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('scenario = "walk"\ngird = 1', r"sweep .*unknown key 'gird'"),
        ("[grid]\n'plan.steps' = [2]", r"sweep .*bad.toml: missing key 'scenario'"),
        ('scenrio = "crater"', r"unknown key 'scenrio' \(did you mean 'scenario'\?\)"),
        ('scenario = "crater"\n[grid]\n"plan.steps" = 4', r"'grid.plan.steps' must be a non-empty"),
        (
            'scenario = "crater"\n[grid]\n"plan.steps" = []',
            r"'grid.plan.steps' must be a non-empty",
        ),
        ('scenario = "crater"\n[grid]\na = [1]\n[[case]]\nb = 1', r"not both"),
        ('scenario = "crater"\nduration = -1.0', r"'duration' must be positive"),
        (
            'scenario = "crater"\n[grid]\n"control.dcm_gian" = [3.0]',
            r"case 0 \(control.dcm_gian=3\): unknown key 'control.dcm_gian'",
        ),
        ('scenario = "crater"\n[grid]\n"control.dcm_gain" = ["fast"]', r"'control.dcm_gain' must"),
        ('scenario = "crater"\n[grid]\n"perturbation[7].time" = [1.0]', r"outside an array of 3"),
        ('scenario = "crater"\n[grid]\n"control..gain" = [1.0]', r"'' is not a name"),
        ('scenario = "no-such-scenario"', r"unknown scenario 'no-such-scenario'"),
    ],
)
def test_bad_sweep_files_are_refused_by_name(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=message):
        load_sweep(path)


def test_the_cli_refuses_a_bad_sweep_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.toml"
    path.write_text('scenario = "crater"\n[grid]\n"model.mas" = [50.0, 60.0]\n')
    assert main(["sweep", str(path), "--workers", "1"]) == 2
    error = capsys.readouterr().err
    assert "case 0 (model.mas=50): unknown key 'model.mas'" in error
    assert main(["sweep", "no-such-sweep"]) == 2
    assert "built-in ones are dcm-gain" in capsys.readouterr().err


def test_a_failing_case_is_a_row_not_the_end_of_the_sweep(
    small_sweep: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    run = WalkingScenario.run

    def infeasible_at_gain_3(self: WalkingScenario, *args: Any) -> Any:
        if self.parameters.dcm_gain == 3.0:
            raise InfeasibleGaitError("no plan")
        return run(self, *args)

    monkeypatch.setattr(WalkingScenario, "run", infeasible_at_gain_3)
    sweep = load_sweep(small_sweep)
    short = replace(sweep, cases=tuple(c for c in sweep.cases if c.index in (1, 2, 3)))
    rows = run_sweep(short).rows()
    assert [row["error"] for row in rows] == [
        None,
        "InfeasibleGaitError: no plan",
        "InfeasibleGaitError: no plan",
    ]
    assert "dcm_error_rms_m" in rows[0]
    assert "dcm_error_rms_m" not in rows[1]


def test_the_figure_refuses_an_unknown_metric(serial: SweepResult, tmp_path: Path) -> None:
    assert "foothold_error_max_m" in serial.numeric_metrics()
    assert "fell" not in serial.numeric_metrics()
    with pytest.raises(ScenarioError, match="no numeric metric 'speed'"):
        serial.plot(tmp_path, "speed")


def test_the_builtin_sweep_loads() -> None:
    assert "dcm-gain" in builtin_sweeps()
    sweep = load_sweep("dcm-gain")
    assert len(sweep.cases) == 8
    assert sweep.cases[-1].label == "control.dcm_gain=6 perturbation[0].force=[0.0, 250.0, 0.0]"


def test_keys_take_brackets_or_dots() -> None:
    assert normalize_key("perturbation[0].velocity_change") == "perturbation.0.velocity_change"
    assert normalize_key("a.b[1][2].c") == "a.b.1.2.c"
    with pytest.raises(ScenarioError, match="is not a name"):
        normalize_key("a.b]")


def test_push_envelope_gives_the_same_entries_on_every_engine() -> None:
    scenario = replace(WalkingScenario.from_file("point-mass-stairs"), duration=4.0)
    moments = scenario.push_moments(2, ("mid-single",))
    told: list[str] = []

    def envelope(engine: SerialEngine | ProcessEngine) -> list[Any]:
        with engine:
            return push_envelope(
                scenario,
                moments,
                max_speed=2.0,
                iterations=1,
                settle_time=1.0,
                selected_directions=("left", "forward"),
                engine=engine,
                finished=lambda entry: told.append(entry.direction),
            )

    serial = envelope(SerialEngine())
    assert [e.direction for e in serial] == ["left", "forward"]
    assert envelope(ProcessEngine(2)) == serial
    assert sorted(told) == ["forward", "forward", "left", "left"]


def test_engine_options_are_checked() -> None:
    assert isinstance(open_engine(1), SerialEngine)
    assert open_engine(3).description == "3 local processes"
    with pytest.raises(EngineError, match="not both"):
        open_engine(2, "tcp://127.0.0.1:1")
    with pytest.raises(EngineError, match="at least 1"):
        open_engine(0)
    pytest.importorskip("distributed")
    with pytest.raises(EngineError, match="cannot reach a Dask scheduler"):
        DaskEngine("tcp://127.0.0.1:9", timeout=0.5)
