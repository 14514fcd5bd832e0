"""Shared test fixtures: the MSL reference folders and the independent comparison tool
(located by tests/shared_data.py, which says where and what happens when they are absent)."""
from __future__ import annotations

from pathlib import Path

import pytest

from shared_data import missing as _missing, shared_root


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
