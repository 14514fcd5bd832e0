"""Modelica.Blocks: input/output blocks (import name acausal.library.blocks)."""
