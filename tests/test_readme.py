"""The README's whole-body example runs as printed."""

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def test_the_whole_body_walking_example_walks(capsys: pytest.CaptureFixture[str]) -> None:
    text = README.read_text()
    section = text[text.index("## Whole-body walking in code") :]
    match = re.search(r"```python\n(.*?)```", section, re.DOTALL)
    assert match is not None
    exec(compile(match.group(1), "README.md", "exec"), {})
    printed = capsys.readouterr().out
    found = re.search(r"walked to x = ([-0-9.]+) m", printed)
    assert found is not None, printed
    x = float(found.group(1))
    assert x > 0.8  # four steps of 25 cm, and it did not fall on the way
