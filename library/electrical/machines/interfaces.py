"""Modelica.Electrical.Machines.Interfaces: partial machine models and the power balance.

Mechanical sign conventions follow Modelica.Mechanics.Rotational (flange torques positive
into the component); electrical ones Modelica.Electrical.Analog. Angles in rad, angular
velocities in rad/s, torques in N.m, powers in W.
"""
from __future__ import annotations

import math

from acausal import (Component, ModelError, Parameter, ParameterError, Record, Variable, connect,
                     der)
from acausal.library.electrical.analog.interfaces import EPS, NegativePin, PositivePin
from acausal.library.mechanics.rotational.interfaces import Flange_a

#: MSL's protected constant quasiStatic of the DC machines: electrical transients are kept.
QUASI_STATIC = False


class FlangeSupport(Component):
    """Shaft ``flange`` and ``support`` of a component acting between them.

    phi = flange.phi - support.phi [rad];  w = der(phi) [rad/s];  tau = -flange.tau;
    tau = support.tau [N.m] (tau is the torque the component exerts on the shaft, reacted on
    the support).
    """
    flange = Flange_a()
    support = Flange_a()
    phi = Variable(unit="rad", description="Angle between shaft and support")
    tau = Variable(unit="N.m", description="Torque")
    w = Variable(unit="rad/s", description="Relative angular velocity of flange and support")

    def equations(self):
        return super().equations() + [self.phi == self.flange.phi - self.support.phi,
                                      self.w == der(self.phi),
                                      self.tau == -self.flange.tau,
                                      self.tau == self.support.tau]


class PartialPowerBalanceDCMachines(Record):
    """Power balance of a DC machine (all powers in W, bound by the machine):
    powerArmature = va*ia, powerMechanical = wMechanical*tauShaft, powerInertiaStator,
    powerInertiaRotor = J*a*w of the inertias, and the loss powers of armature resistance,
    core, stray load, friction and brushes."""
    powerArmature = Variable(unit="W", description="Electrical armature power")
    powerMechanical = Variable(unit="W", description="Mechanical power")
    powerInertiaStator = Variable(unit="W", description="Stator inertia power")
    powerInertiaRotor = Variable(unit="W", description="Rotor inertia power")
    lossPowerTotal = Variable(unit="W", description="Total loss power")
    lossPowerArmature = Variable(unit="W", description="Armature copper losses")
    lossPowerCore = Variable(unit="W", description="Core losses")
    lossPowerStrayLoad = Variable(unit="W", description="Stray load losses")
    lossPowerFriction = Variable(unit="W", description="Friction losses")
    lossPowerBrush = Variable(unit="W", description="Brush losses")


class PowerBalanceDCPM(PartialPowerBalanceDCMachines):
    """Power balance of the permanent magnet DC machine:
    lossPowerTotal = lossPowerArmature + lossPowerCore + lossPowerStrayLoad +
    lossPowerFriction + lossPowerBrush + lossPowerPermanentMagnet [W]."""
    lossPowerPermanentMagnet = Variable(unit="W", description="Permanent magnet losses")

    def equations(self):
        return super().equations() + [
            self.lossPowerTotal == self.lossPowerArmature + self.lossPowerCore +
            self.lossPowerStrayLoad + self.lossPowerFriction + self.lossPowerBrush +
            self.lossPowerPermanentMagnet]


class PartialBasicMachine(Component):
    """Rotor and stator inertias, friction losses, shaft and (optional) support of a machine.

    phiMechanical = flange.phi - internalSupport.phi [rad] (start 0);
    wMechanical = der(phiMechanical) [rad/s] (start 0);
    tauElectrical = inertiaRotor.flange_a.tau [N.m] (the electromagnetic torque);
    tauShaft = -flange.tau [N.m].
    Sub-components (MSL names): inertiaRotor (J = Jr), inertiaStator (J = Js), friction
    (Losses.Friction with frictionParameters), fixed (if not useSupport), the connector
    internalSupport (the housing), support (if useSupport). useThermalPort must be false.
    Jr, Js [kg.m2] >= 0 (Js defaults to Jr).
    """
    Jr = Parameter(0.15, unit="kg.m2", min=0.0, description="Rotor's moment of inertia")
    useSupport = Parameter(False, description="Enable / disable (=fixed stator) support")
    useThermalPort = Parameter(False, description="Enable / disable (=fixed temperatures) "
                                                  "thermal port")
    phiMechanical = Variable(0.0, unit="rad",
                             description="Mechanical angle of rotor against stator")
    wMechanical = Variable(0.0, unit="rad/s", display_unit="rev/min",
                           description="Mechanical angular velocity of rotor against stator")
    tauElectrical = Variable(unit="N.m", description="Electromagnetic torque")
    tauShaft = Variable(unit="N.m", description="Shaft torque")
    flange = Flange_a()

    #: the friction reference speed default (MSL frictionParameters(wRef=...)); subclasses
    #: set it in friction_defaults()
    def friction_defaults(self) -> dict:
        return {}

    def build(self):
        from acausal.library.mechanics.rotational.components import Fixed, Inertia
        from acausal.library.mechanics.rotational.interfaces import Support

        from ._records import record
        from .losses import Friction, FrictionParameters
        super().build()
        if self.useThermalPort:
            raise ModelError(f"{type(self).__name__} '{self.full_name()}': useThermalPort=true "
                             f"is not available (acausal has no thermal library); the machine "
                             f"runs at its operational temperatures")
        self.Js = Parameter(self.Jr, unit="kg.m2", min=0.0,
                            description="Stator's moment of inertia")
        record(self, "frictionParameters", FrictionParameters, **self.friction_defaults())
        self.inertiaRotor = Inertia(J=self.Jr)
        if self.useSupport:
            self.support = Flange_a()
        self.inertiaStator = Inertia(J=self.Js)
        if not self.useSupport:
            self.fixed = Fixed()
        self.friction = Friction(frictionParameters=self.frictionParameters)
        self.internalSupport = Support()
        connect(self.inertiaRotor.flange_b, self.flange)
        if self.useSupport:
            connect(self.inertiaStator.flange_b, self.support)
        else:
            connect(self.internalSupport, self.fixed.flange)
        connect(self.internalSupport, self.inertiaStator.flange_a)
        connect(self.inertiaRotor.flange_b, self.friction.flange)
        connect(self.friction.support, self.internalSupport)

    def equations(self):
        return super().equations() + [
            self.phiMechanical == self.flange.phi - self.internalSupport.phi,
            self.wMechanical == der(self.phiMechanical),
            self.tauElectrical == self.inertiaRotor.flange_a.tau,
            self.tauShaft == -self.flange.tau]


class PartialBasicDCMachine(PartialBasicMachine):
    """Armature circuit, loss models and power balance common to the DC machines.

    Armature path (MSL's structure): pin_ap -> strayLoad -> ra -> la -> (air gap of the
    subclass) -> brush -> pin_an; core in parallel to la and the air gap.
    va = pin_ap.v - pin_an.v [V];  ia = pin_ap.i [A] (start 0).
    ra: Analog.Basic.Resistor with R = Ra at T_ref = TaRef, alpha = convertAlpha(alpha20a,
    TaRef), at the temperature T = TaOperational [K];  la: InductorDC with L = La [H] > 0.
    Loss records (zero losses by default): frictionParameters (wRef = wNominal),
    coreParameters (m = 1, VRef = ViNominal, wRef = wNominal), strayLoadParameters
    (IRef = IaNominal, wRef = wNominal), brushParameters (ILinear = 0.01*IaNominal).
    Derived (protected in MSL): ViNominal [V] (subclass, nominal induced voltage; must be
    > eps, i.e. VaNominal > Ra*IaNominal), psi_eNominal [Wb] (subclass),
    turnsRatio = ViNominal/(wNominal*psi_eNominal). wNominal [rad/s] > 0.
    powerBalance (a power balance record) binds powerArmature = va*ia,
    powerMechanical = wMechanical*tauShaft, powerInertiaStator/Rotor = J*a*w and the loss
    powers of ra, core, strayLoad, friction and brush.
    """
    TaOperational = Parameter(293.15, unit="K", min=0.0,
                              description="Operational armature temperature")
    VaNominal = Parameter(100.0, unit="V", description="Nominal armature voltage")
    IaNominal = Parameter(100.0, unit="A", description="Nominal armature current (>0..Motor, "
                                                       "<0..Generator)")
    wNominal = Parameter(1425 * 2 * math.pi / 60, unit="rad/s", description="Nominal speed")
    TaNominal = Parameter(293.15, unit="K", min=0.0, description="Nominal armature temperature")
    Ra = Parameter(0.05, unit="Ohm", description="Armature resistance at TaRef")
    TaRef = Parameter(293.15, unit="K", min=0.0,
                      description="Reference temperature of armature resistance")
    alpha20a = Parameter(0.0, unit="1/K",
                         description="Temperature coefficient of armature resistance")
    La = Parameter(0.0015, unit="H", description="Armature inductance")
    va = Variable(unit="V", description="Armature voltage")
    ia = Variable(0.0, unit="A", description="Armature current")
    pin_ap = PositivePin()
    pin_an = NegativePin()

    #: power balance record class (MSL's replaceable powerBalance)
    power_balance_class = PartialPowerBalanceDCMachines

    def friction_defaults(self):
        return {"wRef": self.wNominal}

    def nominal_induced_voltage(self):
        """ViNominal [V] (an expression of the parameters); defined by the subclass."""
        raise NotImplementedError

    def nominal_flux(self):
        """psi_eNominal [Wb]; defined by the subclass."""
        raise NotImplementedError

    def build_air_gap(self):
        """Create and connect the air gap and excitation (subclass)."""

    def power_balance_extra(self) -> dict:
        """Bindings of the subclass's extra power balance entries."""
        return {}

    def build(self):
        from acausal.library.electrical.analog.basic import Resistor

        from ._records import final, record
        from .basic_machines.components import InductorDC
        from .losses import BrushParameters, CoreParameters, StrayLoadParameters
        from .losses.dc_machines import Brush, Core, StrayLoad
        from .thermal import convertAlpha
        super().build()
        record(self, "brushParameters", BrushParameters, ILinear=0.01 * self.IaNominal)
        final(self, "ViNominal", self.nominal_induced_voltage(), unit="V",
              description="Nominal induced Voltage")
        final(self, "psi_eNominal", self.nominal_flux(), unit="Wb",
              description="Nominal magnetic flux")
        final(self, "turnsRatio", self.ViNominal / (self.wNominal * self.psi_eNominal),
              description="Ratio of armature turns over number of turns of the excitation "
                          "winding")
        record(self, "coreParameters", CoreParameters, final_values={"m": 1},
               VRef=self.ViNominal, wRef=self.wNominal)
        record(self, "strayLoadParameters", StrayLoadParameters, IRef=self.IaNominal,
               wRef=self.wNominal)
        self.ra = Resistor(R=self.Ra, T_ref=self.TaRef, alpha=convertAlpha(self.alpha20a,
                                                                           self.TaRef),
                           T=self.TaOperational)
        self.la = InductorDC(L=self.La, quasiStatic=QUASI_STATIC)
        self.brush = Brush(brushParameters=self.brushParameters)
        self.core = Core(coreParameters=self.coreParameters)
        self.strayLoad = StrayLoad(strayLoadParameters=self.strayLoadParameters)
        connect(self.la.p, self.ra.n)
        connect(self.brush.n, self.pin_an)
        connect(self.pin_ap, self.strayLoad.p)
        connect(self.strayLoad.n, self.ra.p)
        connect(self.strayLoad.support, self.internalSupport)
        connect(self.la.p, self.core.p)
        connect(self.core.n, self.brush.p)
        connect(self.inertiaRotor.flange_b, self.strayLoad.flange)
        self.build_air_gap()
        st, rt = self.inertiaStator, self.inertiaRotor
        self.powerBalance = self.power_balance_class(
            powerArmature=self.va * self.ia,
            powerMechanical=self.wMechanical * self.tauShaft,
            powerInertiaStator=st.J * st.a * st.w,
            powerInertiaRotor=rt.J * rt.a * rt.w,
            lossPowerArmature=self.ra.LossPower,
            lossPowerCore=self.core.lossPower,
            lossPowerStrayLoad=self.strayLoad.lossPower,
            lossPowerFriction=self.friction.lossPower,
            lossPowerBrush=self.brush.lossPower,
            **self.power_balance_extra())

    def validate(self, value):
        if not value("wNominal") > 0:
            raise ParameterError(self, "wNominal", "must be > 0 (turnsRatio = ViNominal/"
                                                   "(wNominal*psi_eNominal))",
                                 value("wNominal"))
        if not value("ViNominal") > EPS:
            raise ParameterError(self, "VaNominal", f"has to be > (Ra[+Rse])*IaNominal (+ the "
                                                    f"brush voltage drop): the nominal induced "
                                                    f"voltage ViNominal = "
                                                    f"{value('ViNominal'):g} V must be "
                                                    f"positive", value("VaNominal"))
        if value("Ra") == 0:
            raise ParameterError(self, "Ra", "must not be zero (the armature resistor ra "
                                             "computes ia = v/R_actual in the sorted "
                                             "equations)", value("Ra"))
        if not value("La") > 0:
            raise ParameterError(self, "La", "must be > 0 (the armature inductor: der(ia) = "
                                             "v/La)", value("La"))

    def equations(self):
        return super().equations() + [self.va == self.pin_ap.v - self.pin_an.v,
                                      self.ia == self.pin_ap.i]


__all__ = ["FlangeSupport", "PartialPowerBalanceDCMachines", "PowerBalanceDCPM",
           "PartialBasicMachine", "PartialBasicDCMachine"]
