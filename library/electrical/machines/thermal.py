"""Modelica.Electrical.Machines.Thermal: temperature dependence of winding resistances.

The functions work on numbers and on CasADi expressions of parameters alike (temperatures in
K, temperature coefficients in 1/K). The machines' thermal ports and thermal ambients are not
available: every machine runs at its fixed operational temperatures (useThermalPort=false).
"""
from __future__ import annotations

#: Modelica.Electrical.Machines.Thermal.Constants: linear temperature coefficients of
#: conductor materials at 20 degC [1/K] (MSL's names).
alpha20Zero = 0.0
alpha20Aluminium = 4.0e-3
alpha20Brass = 1.1e-3
alpha20Bronze = 0.8e-3
alpha20Copper = 3.92e-3

#: 20 degC [K], the temperature the coefficients alpha20 refer to.
T20 = 293.15


def convertAlpha(alpha1, T2, T1=T20):
    """Temperature coefficient alpha1 [1/K] given at T1 [K] (default 20 degC) converted to
    temperature T2 [K]: alpha2 = alpha1/(1 + alpha1*(T2 - T1))."""
    return alpha1 / (1 + alpha1 * (T2 - T1))


def convertResistance(RRef, TRef, alpha20, T):
    """Resistance RRef [Ohm] at TRef [K] converted to the temperature T [K]:
    R = RRef*(1 + convertAlpha(alpha20, TRef)*(T - TRef)), alpha20 [1/K] given at 20 degC."""
    return RRef * (1 + convertAlpha(alpha20, TRef) * (T - TRef))


def linearTemperatureDependency(RRef, TRef, alpha20, T):
    """A value (e.g. a resistance) RRef at TRef [K] converted to the temperature T [K] (the
    same law as convertResistance)."""
    return RRef * (1 + convertAlpha(alpha20, TRef) * (T - TRef))


__all__ = ["alpha20Zero", "alpha20Aluminium", "alpha20Brass", "alpha20Bronze", "alpha20Copper",
           "T20", "convertAlpha",
           "convertResistance", "linearTemperatureDependency"]
