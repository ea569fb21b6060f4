import json
from pathlib import Path

import numpy as np
import pytest

import footfall
from footfall import errors
from footfall.cli import main
from footfall.scenarios import OrientationScenario, run_orientation_tracking
from footfall.scenarios.bisection import EnvelopeEntry


def test_orientation_writes_metrics_log_and_plot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["orientation", "--out", str(tmp_path), "--duration", "3"]) == 0
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["initial_error_deg"] == pytest.approx(170.0, abs=0.01)
    assert metrics["final_error_deg"] < 0.5
    assert metrics["max_angular_speed_per_axis_rad_s"] <= metrics["angular_speed_limit_rad_s"]
    log = np.load(tmp_path / "log.npz")
    assert log["zeta"].shape == (3001, 4)
    assert (tmp_path / "orientation_tracking.png").stat().st_size > 10_000
    assert "settling_time_1deg_s" in capsys.readouterr().out


def test_speed_limit_is_enforced_by_the_attractors() -> None:
    slow = run_orientation_tracking(OrientationScenario(max_angular_speed=1.5, duration=4.0))
    fast = run_orientation_tracking(OrientationScenario(max_angular_speed=50.0, duration=4.0))
    assert np.abs(slow.omega).max() <= 1.5 + 1e-9
    assert np.abs(fast.omega).max() > 1.5  # the limit was binding


def test_footfall_errors_become_an_exit_status(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["orientation", "--duration", "0", "--no-plots"]) == 2
    assert "duration must be positive" in capsys.readouterr().err
    assert main(["simulate", "no-such-scenario"]) == 2
    assert "built-in ones are" in capsys.readouterr().err


@pytest.mark.parametrize("command", [["simulate", "walk"], ["replay", "out/walk-talos"]])
def test_the_video_options_reach_the_video_settings(command: list[str]) -> None:
    from footfall.cli import _video_settings, build_parser

    parser = build_parser()
    default = _video_settings(parser.parse_args(command))
    assert (default.quality, default.width, default.height) == ("auto", 640, 480)
    chosen = _video_settings(
        parser.parse_args([*command, "--video-quality", "fast", "--resolution", "320x240"])
    )
    assert (chosen.quality, chosen.width, chosen.height) == ("fast", 320, 240)
    with pytest.raises(SystemExit):  # argparse names the choices
        parser.parse_args([*command, "--video-quality", "best"])


def test_scenarios_lists_the_built_in_ones(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenarios"]) == 0
    assert "crater" in capsys.readouterr().out


def test_every_named_error_derives_from_footfall_error() -> None:
    named = [
        value
        for value in vars(errors).values()
        if isinstance(value, type) and issubclass(value, Exception)
    ]
    assert len(named) > 5
    assert all(issubclass(error, footfall.FootfallError) for error in named)
    assert issubclass(errors.ShapeMismatchError, ValueError)


def test_push_envelope_takes_all_phases_and_the_horizontal_directions(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from footfall.scenarios import push_envelope as envelope

    asked: list[tuple[dict[str, float], tuple[str, ...]]] = []

    def record(variant, moments, max_speed, iterations, settle, chosen, **_):  # type: ignore[no-untyped-def]
        asked.append((dict(moments), tuple(chosen)))
        return [EnvelopeEntry(d, phase, 0.1, 0.2) for d in chosen for phase in moments]

    monkeypatch.setattr(envelope, "push_envelope", record)
    args = ["push-envelope", "walk-push", "--robot", "g1", "--phases", "all"]
    assert main([*args, "--directions", "horizontal", "--out", str(tmp_path)]) == 0
    moments, chosen = asked[0]  # the first variant's (step adjustment on)
    assert tuple(moments) == tuple(envelope.PHASES)
    assert sorted(chosen) == sorted(envelope.horizontal_directions())
    assert len(chosen) == 8
