"""Modelica.Mechanics (import name acausal.library.mechanics)."""
