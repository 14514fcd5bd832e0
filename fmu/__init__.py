"""FMU export (import name acausal.fmu)."""
