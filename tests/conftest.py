"""Shared test fixtures.

The shared folder (MSL reference results, the independent comparison tool) is not part of the
repository. It is found at $ACAUSAL_SHARED, else /work/shared, else ../shared next to the
repository root. Tests that need it are skipped when it is absent, unless
ACAUSAL_REQUIRE_REFERENCES=1, which turns the skip into a failure (for CI runs that must
check the references).
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def _candidates() -> list[Path]:
    env = os.environ.get("ACAUSAL_SHARED")
    return [Path(env)] if env else [Path("/work/shared"), REPO.parent / "shared"]


def shared_root() -> Path | None:
    """The shared folder, or None when none of the candidate places has one."""
    return next((c for c in _candidates() if c.is_dir()), None)


def _missing(what: str):
    searched = ", ".join(dict.fromkeys(str(c) for c in _candidates()))
    message = f"{what} not found (searched {searched}; set ACAUSAL_SHARED to the shared folder)"
    if os.environ.get("ACAUSAL_REQUIRE_REFERENCES") == "1":
        pytest.fail(message + " and ACAUSAL_REQUIRE_REFERENCES=1 requires it")
    pytest.skip(message)


@pytest.fixture
def msl_reference():
    """``msl_reference(name)``: the folder of an MSL reference result
    (``<shared>/reference/msl/<name>``, holding reference.csv and experiment.json)."""
    def lookup(name: str) -> Path:
        root = shared_root()
        folder = None if root is None else root / "reference" / "msl" / name
        if folder is None or not (folder / "reference.csv").is_file():
            _missing(f"MSL reference result '{name}'")
        return folder
    return lookup


@pytest.fixture
def compare_tool() -> Path:
    """The independent reference comparison script ``<shared>/tools/compare_results.py``."""
    root = shared_root()
    tool = None if root is None else root / "tools" / "compare_results.py"
    if tool is None or not tool.is_file():
        _missing("the comparison tool tools/compare_results.py")
    return tool
