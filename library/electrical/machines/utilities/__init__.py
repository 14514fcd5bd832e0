"""Modelica.Electrical.Machines.Utilities: ``parameter_records`` (machine data records)."""
from . import parameter_records  # noqa: F401
from .parameter_records import DcPermanentMagnetData  # noqa: F401

__all__ = ["parameter_records", "DcPermanentMagnetData"]
