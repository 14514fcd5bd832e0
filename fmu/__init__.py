"""FMU export (import name acausal.fmu): ``export_fmu(model, "M.fmu", fmi_version=2|3,
fmu_type="me"|"cs")`` writes an FMI 2.0 or 3.0 FMU, Model Exchange or Co-Simulation, whose
binary is C generated from the compiled model plus the hand-written runtime of fmu/runtime.
"""
from .export import ExportInfo, FMUExportError, export_fmu

__all__ = ["export_fmu", "FMUExportError", "ExportInfo"]
