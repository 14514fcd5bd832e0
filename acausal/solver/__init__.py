"""Initialisation, integration and events."""
