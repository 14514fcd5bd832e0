"""Where the tests find the shared folder (MSL reference results, the independent comparison
tool), which is not part of the repository: $ACAUSAL_SHARED, else /work/shared, else ../shared
beside the repository. A test that needs a missing file is skipped with the reason, or fails
when ACAUSAL_REQUIRE_REFERENCES=1 (CI, where the references must be there)."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def shared_root() -> Path | None:
    """The shared folder, or None when none of the candidate places has one."""
    env = os.environ.get("ACAUSAL_SHARED")
    candidates = [Path(env)] if env else [Path("/work/shared"), REPO.parent / "shared"]
    return next((c for c in candidates if c.is_dir()), None)


def missing(what: str):
    """Skip (or, with ACAUSAL_REQUIRE_REFERENCES=1, fail) because `what` is not there."""
    message = (f"{what} not found (looked in $ACAUSAL_SHARED, /work/shared and "
               f"{REPO.parent / 'shared'})")
    if os.environ.get("ACAUSAL_REQUIRE_REFERENCES") == "1":
        pytest.fail(message + " and ACAUSAL_REQUIRE_REFERENCES=1")
    pytest.skip(message)


def shared_path(*parts: str) -> Path:
    """<shared>/<parts...>, skipping or failing the test when it does not exist."""
    root = shared_root()
    path = None if root is None else root.joinpath(*parts)
    if path is None or not path.exists():
        missing("/".join(parts))
    return path
