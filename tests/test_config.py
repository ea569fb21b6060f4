"""Strict scenario tables: misspelled keys named with the nearest one; dotted overrides."""

from __future__ import annotations

from pathlib import Path

import pytest

from footfall.errors import ScenarioError
from footfall.scenarios.common import read_scenario_file
from footfall.scenarios.config import Table, merged_tables, with_overrides


def test_a_misspelled_required_key_is_reported_as_unknown_with_the_nearest_one() -> None:
    table = Table({"step_lenght": 0.3, "step_width": 0.2}, "plan")
    with pytest.raises(
        ScenarioError, match=r"unknown key 'plan.step_lenght' \(did you mean 'step_length'\?\)"
    ):
        table.get("step_length", float)


def test_a_missing_key_is_not_taken_for_a_typo_of_another_known_key() -> None:
    # step_width resembles step_length (ratio 0.67) but is a key of its own.
    table = Table({"step_length": 0.3}, "plan")
    with pytest.raises(ScenarioError, match=r"missing key 'plan.step_width'"):
        table.get("step_width", float)


def test_finish_names_the_nearest_key_read() -> None:
    table = Table({"dcm_gain": 3.0, "clearence": 0.05}, "control")
    table.get("dcm_gain", float)
    table.get("clearance", float, 0.05)
    with pytest.raises(
        ScenarioError, match=r"unknown key 'control.clearence' \(did you mean 'clearance'\?\)"
    ):
        table.finish()
    bare = Table({"zzz": 1}, "")
    with pytest.raises(ScenarioError, match=r"^unknown key 'zzz'$"):
        bare.finish()


def test_overrides_set_dotted_keys_in_a_copy() -> None:
    data = {"plan": {"steps": 19}, "perturbation": [{"time": 1.0}]}
    changed = with_overrides(
        data,
        {"plan.steps": 4, "perturbation.0.time": 2.0, "robots.g1.plan.step_length": 0.15},
    )
    assert changed["plan"]["steps"] == 4
    assert changed["perturbation"][0]["time"] == 2.0
    assert changed["robots"] == {"g1": {"plan": {"step_length": 0.15}}}
    assert data == {"plan": {"steps": 19}, "perturbation": [{"time": 1.0}]}  # untouched


def test_overrides_through_values_or_outside_arrays_are_refused() -> None:
    with pytest.raises(ScenarioError, match=r"'plan.steps' is not a table"):
        with_overrides({"plan": {"steps": 3}}, {"plan.steps.x": 1})
    with pytest.raises(ScenarioError, match="index '3' outside an array of 1"):
        with_overrides({"perturbation": [{}]}, {"perturbation.3.time": 1.0})


def test_merged_tables_replace_keys_sub_table_by_sub_table_and_lists_whole() -> None:
    base = {"a": 1, "plan": {"steps": 19, "step_length": 0.3}, "items": [{"x": 1}, {"x": 2}]}
    extra = {"plan": {"steps": 4}, "items": [{"x": 3}], "new": {"k": True}}
    merged = merged_tables(base, extra)
    assert merged == {
        "a": 1,
        "plan": {"steps": 4, "step_length": 0.3},
        "items": [{"x": 3}],
        "new": {"k": True},
    }
    assert base["plan"] == {"steps": 19, "step_length": 0.3}  # the inputs stay as they were


def test_a_scenario_on_a_base_file_beside_it_takes_its_keys(tmp_path: Path) -> None:
    (tmp_path / "mine.toml").write_text('base = "walk"\nname = "mine"\n[plan]\nsteps = 4\n')
    (tmp_path / "on-mine.toml").write_text('base = "mine.toml"\n[control]\ndcm_gain = 2.0\n')
    data, folder = read_scenario_file(tmp_path / "on-mine.toml")
    assert folder == tmp_path
    assert data["plan"] == {**read_scenario_file("walk")[0]["plan"], "steps": 4}  # type: ignore[dict-item]
    assert data["control"] == {"dcm_gain": 2.0, "clearance": 0.05}
    assert "name" not in data  # the file's stem names it
    assert "base" not in data
