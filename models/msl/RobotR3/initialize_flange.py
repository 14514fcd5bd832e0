"""Modelica.Mechanics.Rotational.Components.InitializeFlange, which the axis models use.

It belongs in ``acausal.library.mechanics.rotational.components``; it lives here until the
rotational library has it.
"""
from __future__ import annotations

from acausal import Parameter, RealInput, Variable, der
from acausal.lang.declarations import STATE_SELECT
from acausal.library.blocks.interfaces import Block
from acausal.library.mechanics.rotational.interfaces import Flange_b


class InitializeFlange(Block):
    """Initialises a flange with the angle phi_start [rad], speed w_start [rad/s] and angular
    acceleration a_start [rad/s2] given as inputs (usually reference signals of a bus).

    phi_flange = flange.phi, w_flange = der(phi_flange), flange.tau = 0 (the component
    exerts no torque); initially phi_flange = phi_start (use_phi_start), w_flange =
    w_start (use_w_start), der(w_flange) = a_start (use_a_start); an input exists only when
    its use_* flag is true. stateSelect is the state priority of phi_flange and w_flange.
    MSL states the three initial equations in protected sub-models (set_phi_start,
    set_w_start, set_a_start, set_flange_tau); here they are the component's own equations,
    which is the same flat system.
    """
    use_phi_start = Parameter(True, description="= true, if initial angle is defined by input "
                                                "phi_start, otherwise not initialized")
    use_w_start = Parameter(True, description="= true, if initial speed is defined by input "
                                              "w_start, otherwise not initialized")
    use_a_start = Parameter(True, description="= true, if initial angular acceleration is "
                                              "defined by input a_start, otherwise not "
                                              "initialized")
    stateSelect = Parameter("default", choices=STATE_SELECT,
                            description="Priority to use flange angle and speed as states")
    flange = Flange_b()

    def build(self):
        if self.use_phi_start:
            self.phi_start = RealInput(unit="rad", description="Initial angle of flange")
        if self.use_w_start:
            self.w_start = RealInput(unit="rad/s", description="Initial speed of flange")
        if self.use_a_start:
            self.a_start = RealInput(unit="rad/s2",
                                     description="Initial angular acceleration of flange")
        self.phi_flange = Variable(unit="rad", state_select=self.stateSelect,
                                   description="Flange angle")
        self.w_flange = Variable(unit="rad/s", state_select=self.stateSelect,
                                 description="= der(phi_flange)")

    def equations(self):
        return [self.phi_flange == self.flange.phi,
                self.w_flange == der(self.phi_flange),
                self.flange.tau == 0]

    def initial_equations(self):
        eqs = []
        if self.use_phi_start:
            eqs.append(self.phi_flange == self.phi_start)
        if self.use_w_start:
            eqs.append(self.w_flange == self.w_start)
        if self.use_a_start:
            eqs.append(der(self.w_flange) == self.a_start)
        return eqs
