"""The docs pages' commands and Python examples run as they are (short durations)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = sorted((ROOT / "docs").glob("*.md"))
BLOCK = re.compile(r"```(sh|python)\n(.*?)```", re.DOTALL)


def blocks(language: str) -> list[tuple[str, str]]:
    """Return (page, code) for each block of ``language`` in the docs pages."""
    return [
        (page.name, code)
        for page in DOCS
        for lang, code in BLOCK.findall(page.read_text())
        if lang == language
    ]


def in_workdir(tmp_path: Path) -> Path:
    """Return a folder that, like the repository, has ``.venv`` (linked) and ``docs``."""
    (tmp_path / ".venv").symlink_to(Path(sys.prefix))
    return tmp_path


def test_every_page_has_a_command() -> None:
    pages = {page for page, _ in blocks("sh")}
    assert pages == {page.name for page in DOCS}


@pytest.mark.parametrize(("page", "code"), blocks("sh"))
def test_shell_commands_run(page: str, code: str, tmp_path: Path) -> None:
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "MUJOCO_GL": "egl"}
    done = subprocess.run(
        ["bash", "-euo", "pipefail", "-c", code],
        cwd=in_workdir(tmp_path),
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, f"{page}:\n{code}\n{done.stdout}\n{done.stderr}"


@pytest.mark.parametrize(("page", "code"), blocks("python"))
def test_python_examples_run(
    page: str, code: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    exec(compile(code, page, "exec"), {"__name__": "__docs__"})
