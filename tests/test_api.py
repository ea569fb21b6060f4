"""The top-level API, provenance, progress reports and the metrics glossary."""

from __future__ import annotations

import io
import json
import re
import subprocess
import sys
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import pytest

import footfall
from footfall.errors import ScenarioError
from footfall.metrics import METRICS, glossary_markdown
from footfall.progress import RunProgress, TrialProgress
from footfall.scenarios.registry import KINDS

ROOT = Path(__file__).resolve().parent.parent


def test_import_footfall_loads_neither_numpy_nor_mujoco() -> None:
    code = "import sys, footfall; assert footfall.__version__; print(sorted(sys.modules))"
    loaded = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert "'numpy'" not in loaded
    assert "'mujoco'" not in loaded


def test_simulate_applies_dotted_overrides_and_saves_with_provenance(tmp_path: Path) -> None:
    result = footfall.simulate("crater", duration=1.0, overrides={"plan.steps": 2})
    assert result.metrics["fell"] is False
    assert result.log["time"][-1] == pytest.approx(1.0)
    written = result.save(tmp_path)
    assert tmp_path / "metrics.json" in written
    assert tmp_path / "log.npz" in written
    saved = json.loads((tmp_path / "metrics.json").read_text())
    made = saved["provenance"]
    assert made["scenario"] == "crater"
    assert made["scenario_tables"]["plan"]["steps"] == 2
    assert made["scenario_tables"]["model"]["mass"] == 60.0
    assert made["robot"] is None
    assert made["footfall_version"] == footfall.__version__
    assert made["packages"]["numpy"]
    assert re.fullmatch(r"\d+\.\d+\.\d+", made["daqp_compiled"])  # the version compiled in
    assert made["wall_time_s"] > 0.0
    assert "plan.steps" in made["command"]
    assert "git_revision" in made  # None without git


def test_overrides_refuse_unknown_keys_by_name() -> None:
    with pytest.raises(
        ScenarioError, match=r"unknown key 'plan.step_lenght' \(did you mean 'step_length'\?\)"
    ):
        footfall.load("crater", overrides={"plan.step_lenght": 0.3})
    with pytest.raises(ScenarioError, match="takes no robot"):
        footfall.load("crater", robot="g1")


def test_the_steps_key_counts_steps_and_the_plan_adds_a_closing_one() -> None:
    loaded = footfall.load("crater", overrides={"plan.steps": 4})
    footsteps = loaded.experiment.footsteps  # type: ignore[attr-defined]
    assert len(footsteps) == 4 + 3
    assert "4 steps and a closing one" in loaded.experiment.summary()


def test_scenarios_show_prints_a_builtin_toml(capsys: pytest.CaptureFixture[str]) -> None:
    from footfall.cli import main

    assert main(["scenarios", "--show", "walk"]) == 0
    text = capsys.readouterr().out
    assert 'kind = "whole-body-walk"' in text
    assert main(["scenarios", "--show", "nowhere"]) == 2


def test_help_shows_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    from footfall.cli import main

    with pytest.raises(SystemExit):
        main(["push-envelope", "--help"])
    assert "(default: 6)" in capsys.readouterr().out


class Clock:
    """A wall clock that advances 1 s per reading."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        self.now += 1.0
        return self.now


def test_progress_prints_plain_lines_with_rate_and_time_left_off_a_terminal() -> None:
    stream = io.StringIO()
    progress = RunProgress(10.0, stream=stream, terminal=False, clock=Clock())
    for k in range(21):
        progress(k / 20)
    progress.done()
    text = stream.getvalue()
    assert "\r" not in text
    lines = text.splitlines()
    assert 10 <= len(lines) <= 12  # one per tenth, and the end
    assert "real time" in lines[0]
    assert "left" in lines[0]
    assert lines[-1].startswith("  simulating ... done in")


def test_progress_names_what_it_reports_on() -> None:
    stream = io.StringIO()
    progress = RunProgress(
        4.0, stream=stream, terminal=False, clock=Clock(), action="rendering video"
    )
    progress(0.5)
    progress.done()
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("  rendering video ...  50 % (2 / 4 s simulated")
    assert lines[-1].startswith("  rendering video ... done in")


def test_trial_progress_counts_trials_with_elapsed_and_left() -> None:
    stream = io.StringIO()
    trials = TrialProgress(4, stream=stream, clock=Clock())
    trials.report("forward mid: 0.5 m/s")
    assert stream.getvalue() == "  [1/4] forward mid: 0.5 m/s (1 s elapsed, 3 s left)\n"


def flat_keys(metrics: Mapping[str, Any], prefix: str = "") -> Iterator[str]:
    """Yield every key, nested ones dotted."""
    for key, value in metrics.items():
        yield prefix + key
        if isinstance(value, dict):
            yield from flat_keys(value, f"{prefix}{key}.")


SHORT_RUNS = {  # one built-in scenario per kind (and force-focus for its own metric)
    "walking": ("crater", 1.0),
    "running": ("force-focus", 2.0),
    "transition": ("walk-run-walk", 1.0),
    "whole-body-walk": ("walk-push", 1.0),
    "balance": ("stand-push", 0.5),
    "stand-reach": ("stand-reach", 0.5),
    "whole-body-run": ("run", 4.4),  # its walk hands over to the run at 4.2 s
}


def test_short_runs_cover_every_kind() -> None:
    assert set(SHORT_RUNS) == set(KINDS)


@pytest.mark.parametrize("kind", sorted(SHORT_RUNS))
def test_every_metric_of_a_short_run_is_in_the_glossary(kind: str) -> None:
    name, duration = SHORT_RUNS[kind]
    result = footfall.simulate(name, duration=duration)
    for run in result.outcome.runs:
        for key in flat_keys(run.metrics):
            assert key in METRICS, f"{kind}: {key} has no glossary entry"
            assert kind in METRICS[key].kinds, f"{key}: {kind} not among its kinds"


def test_docs_metrics_page_is_the_glossary() -> None:
    assert (ROOT / "docs" / "metrics.md").read_text() == glossary_markdown()
