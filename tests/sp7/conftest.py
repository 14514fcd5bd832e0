"""The SP7 package lives in models/sp7/ and is imported as ``sp7``, as models/sp7.py will import
it (the CLI puts a model file's folder on sys.path); the same here for the tests."""
from __future__ import annotations

import sys
from pathlib import Path

MODELS = str(Path(__file__).resolve().parents[2] / "models")
if MODELS not in sys.path:
    sys.path.insert(0, MODELS)
