"""acausal.library.electrical.machines: the permanent magnet DC machine against hand
calculations.

Steady state at constant armature voltage with a constant load torque (speed, current,
torque from the voltage constant kPhi = ViNominal/wNominal), the power balance (instantaneous
at steady state, integrated over a start-up), each loss model in operation, the temperature
dependence of the armature resistance, the support reaction, the parameter records and their
propagation, and the parameter checks. The minimal reproducer of a solver problem met while
writing the machine models (written with acausal.lang only) is at the end.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from acausal import Experiment, Model, ModelError, Parameter, ParameterError, Variable, connect
from acausal import der, if_else, time
from acausal.compiler.pipeline import compile_model
from acausal.library.electrical.analog import ConstantVoltage, Ground
from acausal.library.electrical.machines import (DC_PermanentMagnet, DcPermanentMagnetData,
                                                 brushVoltageDrop, convertAlpha,
                                                 convertResistance, thermal)
from acausal.library.mechanics.rotational import ConstantTorque, Fixed, Inertia
from acausal.simulate import simulate

W_NOMINAL = 1425 * 2 * math.pi / 60
KPHI = (100 - 0.05 * 100) / W_NOMINAL          # ViNominal/wNominal of the default machine


def drive(dcpm_modifiers=None, *, V=100.0, TL=40.0, stop=2.0, support=False, steady=False):
    """A DC machine on a constant voltage V, driving a load inertia (0.15 kg.m2) against the
    constant load torque TL. It starts at rest with zero current, or (steady=True) in the
    steady state: der(ia) = 0 and der(w) = 0 are the initial equations."""
    mods = dict(dcpm_modifiers or {})
    start = {} if steady else {"wMechanical": {"fixed": True}, "ia": {"fixed": True}}

    class Drive(Model):
        experiment = Experiment(stop_time=stop, interval=stop / 1000, tolerance=1e-9)
        Va = Parameter(V, unit="V")
        TLoad = Parameter(TL, unit="N.m")

        def initial_equations(self):
            if not steady:
                return []
            return [der(self.dcpm.la.i) == 0, der(self.loadInertia.w) == 0]

        def build(self):
            self.source = ConstantVoltage(V=self.Va)
            self.ground = Ground()
            self.dcpm = DC_PermanentMagnet(useSupport=support, phiMechanical={"fixed": True},
                                           **start, **mods)
            self.loadInertia = Inertia(J=0.15)
            self.load = ConstantTorque(tau_constant=-self.TLoad)
            connect(self.source.p, self.dcpm.pin_ap)
            connect(self.source.n, self.dcpm.pin_an)
            connect(self.source.n, self.ground.p)
            connect(self.dcpm.flange, self.loadInertia.flange_a)
            connect(self.loadInertia.flange_b, self.load.flange)
            if support:
                self.housing = Fixed()
                connect(self.dcpm.support, self.housing.flange)
    return Drive


def final(res, name):
    return float(res[name][-1])


# --- steady state ---------------------------------------------------------------------------
@pytest.mark.parametrize("V, TL", [(100.0, 40.0), (60.0, 63.66), (100.0, 0.0), (50.0, -30.0)])
def test_steady_state_at_constant_voltage(V, TL):
    """ia = TL/kPhi, w = (V - Ra*ia)/kPhi; a negative load (driving torque) makes it a
    generator (ia < 0, speed above the no-load speed)."""
    res = simulate(drive(V=V, TL=TL))
    ia = TL / KPHI
    w = (V - 0.05 * ia) / KPHI
    assert final(res, "dcpm.ia") == pytest.approx(ia, rel=1e-6, abs=1e-6)
    assert final(res, "dcpm.wMechanical") == pytest.approx(w, rel=1e-6)
    assert final(res, "dcpm.tauElectrical") == pytest.approx(TL, rel=1e-6, abs=1e-6)
    assert final(res, "dcpm.tauShaft") == pytest.approx(TL, rel=1e-6, abs=1e-6)
    assert final(res, "dcpm.airGapDC.vai") == pytest.approx(KPHI * w, rel=1e-6)
    assert final(res, "dcpm.va") == pytest.approx(V)
    # the same current through every element of the armature path
    for name in ("dcpm.la.i", "dcpm.ra.i", "dcpm.brush.i", "dcpm.strayLoad.i",
                 "dcpm.airGapDC.ia"):
        assert np.allclose(res[name], res["dcpm.ia"], atol=1e-9)
    # the excitation of the permanent magnet is constant: psi_e = Lme*IeNominal = 1 Wb
    assert np.allclose(res["dcpm.airGapDC.psi_e"], 1.0)
    assert np.allclose(res["dcpm.airGapDC.ie"], 1.0)


def test_electrical_time_constant_at_standstill():
    """With the shaft blocked (a huge load inertia) the armature current rises with the
    time constant La/Ra to V/Ra."""
    class Blocked(Model):
        experiment = Experiment(stop_time=0.2, interval=1e-4, tolerance=1e-9)

        def build(self):
            self.source = ConstantVoltage(V=5.0)
            self.ground = Ground()
            self.dcpm = DC_PermanentMagnet(ia={"fixed": True}, phiMechanical={"fixed": True})
            self.fixed = Fixed()
            connect(self.source.p, self.dcpm.pin_ap)
            connect(self.source.n, self.dcpm.pin_an)
            connect(self.source.n, self.ground.p)
            connect(self.dcpm.flange, self.fixed.flange)

    res = simulate(Blocked)
    t = res.time
    expected = 5.0 / 0.05 * (1 - np.exp(-t * 0.05 / 0.0015))
    assert np.abs(res["dcpm.ia"] - expected).max() < 1e-5
    assert np.abs(res["dcpm.wMechanical"]).max() < 1e-12
    assert np.allclose(res["dcpm.tauElectrical"], KPHI * expected, atol=1e-5)


# --- power balance --------------------------------------------------------------------------
def _balance_terms(res):
    pb = "dcpm.powerBalance."
    return (res[pb + "powerArmature"], res[pb + "powerMechanical"],
            res[pb + "powerInertiaRotor"] + res[pb + "powerInertiaStator"],
            res[pb + "lossPowerTotal"])


def test_power_balance_at_steady_state_and_over_the_start():
    res = simulate(drive(TL=40.0), interval=2e-4)
    p_arm, p_mech, p_inertia, p_loss = _balance_terms(res)
    # steady state: armature power = shaft power + copper losses
    assert p_arm[-1] == pytest.approx(p_mech[-1] + p_loss[-1], rel=1e-7)
    ia = 40.0 / KPHI
    assert p_loss[-1] == pytest.approx(0.05 * ia ** 2, rel=1e-6)
    assert np.allclose(res["dcpm.powerBalance.lossPowerArmature"], res["dcpm.ra.LossPower"])
    # over the start: energy in = energy out + losses + kinetic energy of the rotor +
    # magnetic energy of the armature inductance
    t = res.time
    e_in = np.trapezoid(p_arm, t)
    e_out = np.trapezoid(p_mech + p_loss, t)
    e_kin = 0.5 * 0.15 * final(res, "dcpm.wMechanical") ** 2
    e_mag = 0.5 * 0.0015 * final(res, "dcpm.ia") ** 2
    assert e_in == pytest.approx(e_out + e_kin + e_mag, rel=1e-4)
    # the inertia power is J*a*w of the rotor (the stator is fixed)
    assert np.allclose(p_inertia, 0.15 * res["dcpm.inertiaRotor.a"] * res["dcpm.wMechanical"])
    assert np.allclose(res["dcpm.powerBalance.powerInertiaStator"], 0.0)


# --- losses ---------------------------------------------------------------------------------
LOSSY = {"frictionParameters": {"PRef": 100.0, "power_w": 2.0},
         "coreParameters": {"PRef": 50.0},
         "strayLoadParameters": {"PRef": 30.0, "power_w": 1.0},
         "brushParameters": {"V": 2.0}}


def test_loss_models_in_operation():
    """Started in its steady state (the initialisation solves the nonlinear loss equations),
    the machine stays there; every loss follows its MSL law."""
    # tolerance 1e-8: the brush makes it a DAE, and IDAS fails at 1e-9 from the start (the
    # IDAS restart problem below: the derivatives IDAS starts from are not consistent)
    res = simulate(drive(LOSSY, TL=40.0, stop=0.1, steady=True), tolerance=1e-8)
    for name in ("dcpm.ia", "dcpm.wMechanical"):
        assert np.ptp(res[name]) < 1e-6 * abs(res[name][0])
    w = final(res, "dcpm.wMechanical")
    ia = final(res, "dcpm.ia")
    # the nominal induced voltage includes the brush drop: 100 - 0.05*100 - 2 = 93 V
    kphi = 93.0 / W_NOMINAL
    assert final(res, "dcpm.airGapDC.vai") == pytest.approx(kphi * w, rel=1e-9)
    # friction: tauRef = PRef/wRef at wRef = wNominal, quadratic in the speed
    tau_f = 100.0 / W_NOMINAL * (w / W_NOMINAL) ** 2
    assert final(res, "dcpm.friction.tau") == pytest.approx(-tau_f, rel=1e-9)
    assert final(res, "dcpm.powerBalance.lossPowerFriction") == pytest.approx(tau_f * w)
    # brush: full drop V above ILinear = 0.01*IaNominal = 1 A
    assert final(res, "dcpm.brush.v") == pytest.approx(2.0)
    # core: conductance PRef/VRef^2 (VRef = ViNominal) across the induced voltage
    Gc = 50.0 / 93.0 ** 2
    assert final(res, "dcpm.core.Gc") == pytest.approx(Gc)
    assert final(res, "dcpm.core.i") == pytest.approx(Gc * final(res, "dcpm.core.v"))
    assert final(res, "dcpm.core.v") == pytest.approx(kphi * w, rel=1e-9)
    # stray load: tauRef*(i/IRef)^2*(w/wRef)^power_w, IRef = IaNominal
    tau_s = 30.0 / W_NOMINAL * (ia / 100.0) ** 2 * (w / W_NOMINAL)
    assert final(res, "dcpm.strayLoad.tau") == pytest.approx(-tau_s, rel=1e-9)
    # torque balance of the rotor at steady state and the power balance
    tau_el = final(res, "dcpm.tauElectrical")
    assert tau_el == pytest.approx(40.0 + tau_f + tau_s, rel=1e-7)
    p_arm, p_mech, _, p_loss = (x[-1] for x in _balance_terms(res))
    assert p_arm == pytest.approx(p_mech + p_loss, rel=1e-7)
    losses = sum(final(res, "dcpm.powerBalance." + k) for k in (
        "lossPowerArmature", "lossPowerCore", "lossPowerStrayLoad", "lossPowerFriction",
        "lossPowerBrush"))
    assert p_loss == pytest.approx(losses)
    # the current the source supplies: armature current plus the core current
    assert final(res, "source.i") == pytest.approx(-ia)


def test_brush_voltage_drop_function():
    class BP:
        V, ILinear = 2.0, 1.0
    assert brushVoltageDrop(BP, 5.0) == 2.0
    assert brushVoltageDrop(BP, -5.0) == -2.0
    assert brushVoltageDrop(BP, 0.25) == 0.5

    class NoLoss:
        V, ILinear = 0.0, 1.0
    assert brushVoltageDrop(NoLoss, 5.0) == 0.0


def test_losses_cannot_be_switched_on_without_recompiling():
    compiled = compile_model(drive())
    with pytest.raises(ParameterError, match=r"dcpm\.friction\.frictionParameters\.PRef"):
        simulate(compiled, parameters={"dcpm.frictionParameters.PRef": 10.0})
    # given to the compiler, the value selects the lossy equations
    with_friction = compile_model(drive(steady=True, stop=0.1),
                                  overrides={"dcpm.frictionParameters.PRef": 10.0})
    r0 = simulate(with_friction)
    w = final(r0, "dcpm.wMechanical")
    assert final(r0, "dcpm.friction.tau") == pytest.approx(-10.0 / W_NOMINAL *
                                                          (w / W_NOMINAL) ** 2)
    # the Real loss values of an active loss model can be changed freely
    lossy = compile_model(drive(LOSSY, stop=0.1, steady=True))
    r1 = simulate(lossy, parameters={"dcpm.brushParameters.V": 1.0}, tolerance=1e-8)
    assert final(r1, "dcpm.brush.v") == pytest.approx(1.0)


def test_warm_armature_resistance():
    """ra at TaOperational with alpha20a converted to TaRef: R = Ra*(1 + alpha*(T - TaRef))."""
    alpha20 = thermal.alpha20Copper
    mods = {"alpha20a": alpha20, "TaRef": 293.15, "TaNominal": 348.15, "TaOperational": 368.15}
    res = simulate(drive(mods, TL=40.0, stop=0.3))
    R = 0.05 * (1 + alpha20 * (368.15 - 293.15))
    assert final(res, "dcpm.ra.R_actual") == pytest.approx(R, rel=1e-12)
    assert convertResistance(0.05, 293.15, alpha20, 368.15) == pytest.approx(R)
    # reference temperature different from 20 degC: alpha converted
    assert convertAlpha(alpha20, 313.15) == pytest.approx(alpha20 / (1 + alpha20 * 20))
    # the nominal induced voltage uses the resistance at TaNominal
    vi = 100 - convertResistance(0.05, 293.15, alpha20, 348.15) * 100
    assert final(res, "dcpm.airGapDC.vai") == pytest.approx(
        vi / W_NOMINAL * final(res, "dcpm.wMechanical"), rel=1e-9)


def test_support_takes_the_reaction_torque():
    res = simulate(drive(TL=40.0, support=True))
    # at steady state the machine is in equilibrium: support torque = shaft torque
    assert final(res, "dcpm.support.tau") == pytest.approx(final(res, "dcpm.tauShaft"),
                                                           rel=1e-7)
    assert final(res, "dcpm.wMechanical") == pytest.approx((100 - 0.05 * 40 / KPHI) / KPHI,
                                                           rel=1e-6)


# --- records ------------------------------------------------------------------------------
def test_data_record_and_its_propagation():
    class WithData(Model):
        experiment = Experiment(stop_time=0.5, interval=1e-3, tolerance=1e-8)

        def build(self):
            self.dcpmData = DcPermanentMagnetData()
            d = self.dcpmData
            self.dcpm = DC_PermanentMagnet(
                VaNominal=d.VaNominal, IaNominal=d.IaNominal, wNominal=d.wNominal,
                TaNominal=d.TaNominal, Ra=d.Ra, TaRef=d.TaRef, La=d.La, Jr=d.Jr, Js=d.Js,
                alpha20a=d.alpha20a, frictionParameters=d.frictionParameters,
                coreParameters=d.coreParameters, strayLoadParameters=d.strayLoadParameters,
                brushParameters=d.brushParameters, ia={"fixed": True},
                phiMechanical={"fixed": True}, wMechanical={"fixed": True})
            self.source = ConstantVoltage(V=100.0)
            self.ground = Ground()
            connect(self.source.p, self.dcpm.pin_ap)
            connect(self.source.n, self.dcpm.pin_an)
            connect(self.source.n, self.ground.p)

    compiled = compile_model(WithData)
    v = compiled.tree.values
    assert v["dcpmData.ViNominal"] == pytest.approx(95.0)
    assert v["dcpmData.wNominal"] == pytest.approx(W_NOMINAL)
    assert v["dcpmData.Js"] == v["dcpmData.Jr"] == 0.15
    assert v["dcpmData.coreParameters.VRef"] == pytest.approx(95.0)
    assert v["dcpmData.brushParameters.ILinear"] == pytest.approx(1.0)
    assert v["dcpm.frictionParameters.wRef"] == pytest.approx(W_NOMINAL)
    assert v["dcpm.strayLoadParameters.IRef"] == pytest.approx(100.0)
    assert v["dcpm.turnsRatio"] == pytest.approx(KPHI)
    # a changed record value reaches the machine without recompiling
    res = simulate(compiled, parameters={"dcpmData.Ra": 0.1})
    assert res["dcpm.ra.R"][-1] == pytest.approx(0.1)
    kphi = (100 - 0.1 * 100) / W_NOMINAL
    assert final(res, "dcpm.airGapDC.vai") == pytest.approx(kphi * final(res, "dcpm.wMechanical"))


def test_final_record_parameters_cannot_be_modified():
    with pytest.raises(ModelError, match=r"tauRef is final"):
        compile_model(drive({"frictionParameters": {"tauRef": 1.0}}))
    with pytest.raises(ModelError, match=r"coreParameters.m is final"):
        compile_model(drive({"coreParameters": {"m": 3}}))
    with pytest.raises(ModelError, match=r"ViNominal is final"):
        compile_model(drive({"ViNominal": 90.0}))


def test_thermal_port_is_not_available():
    with pytest.raises(ModelError, match="useThermalPort=true is not available"):
        compile_model(drive({"useThermalPort": True}))


@pytest.mark.parametrize("name, value, fragment", [
    ("wNominal", 0.0, "must be > 0"),
    ("VaNominal", 4.0, "has to be > (Ra[+Rse])*IaNominal"),
    ("Ra", 0.0, "must not be zero"),
    ("La", 0.0, "must be > 0"),
    ("La", -1e-3, "must be > 0"),
    ("Jr", -0.1, "must be >= 0"),
    ("frictionParameters.power_w", 0.0, "must be > 0"),
    ("frictionParameters.PRef", -1.0, "must be >= 0"),
    ("brushParameters.ILinear", 0.0, "must be > 0 when the brush voltage drop V"),
])
def test_invalid_machine_parameters_name_the_parameter(name, value, fragment):
    mods = dict(LOSSY) if name.startswith(("friction", "brush")) else {}
    compiled = compile_model(drive(mods, steady=True, stop=0.1))
    with pytest.raises(ParameterError) as err:
        simulate(compiled, parameters={f"dcpm.{name}": value})
    assert f"dcpm.{name}" in str(err.value) and fragment in str(err.value)


def test_lossy_start_up_from_rest():
    res = simulate(drive(LOSSY, TL=40.0))
    assert res.status == "ok"


# --- reproducer of a solver problem -------------------------------------------------------
IDAS_RESTART_BUG = (
    "solver (Simulator._integrator_options: IDAS with calc_ic=False): at the start and after "
    "every event IDAS begins from derivatives that are not consistent with the state (it does "
    "not compute them); when a derivative is large or jumps (der(x) 0 -> 7.5e4 at a time "
    "event) the error test fails repeatedly at tight tolerances (IDA_ERR_FAIL). Met with "
    "DCPM_CurrentControlled while its loss-free loss models were still a DAE and with the "
    "lossy DC machine; calc_ic=True (a consistent start) fixes both")


def test_repro_idas_restart_after_a_derivative_jump():
    class Jump(Model):
        experiment = Experiment(stop_time=0.2, interval=1e-4, tolerance=1e-7)
        x = Variable(0.0, fixed=True)
        z = Variable(0.0)

        def equations(self):
            # z is an algebraic iteration variable (a nonlinear equation): IDAS is used
            return [der(self.x) == if_else(time < 0.1, 0, 7.5e4) - 100 * self.x,
                    self.z ** 3 + self.z == self.x]

    res = simulate(Jump)
    expected = 750.0 * (1 - math.exp(-100 * 0.1))
    assert res.status == "ok" and res["x"][-1] == pytest.approx(expected, rel=1e-5)
