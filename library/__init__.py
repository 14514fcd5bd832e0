"""Component libraries mirroring the Modelica Standard Library (import name acausal.library)."""
