"""Errors the compiler stages raise about a model's structure."""
from __future__ import annotations

from ..lang.component import ModelError


class StructuralError(ModelError):
    """The model has too many or too few equations (or a structurally singular part).

    over_determined: the equations involved; under_determined: the variables left free."""

    def __init__(self, message, over=(), under=()):
        super().__init__(message)
        self.over_determined = list(over)
        self.under_determined = list(under)
