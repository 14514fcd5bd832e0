"""Modelica.Electrical (import name acausal.library.electrical)."""
