"""The motors' torque held for the original's 4 ms control period, at any plant step.

The original computes the torque once per 4 ms step, from the joint state at the start
of it, and holds it over the step (:mod:`cc_drake.systems.torque_law`). At a plant step
of 4 ms the torque law fed straight into the plant does exactly that. At a finer step
(the small-step references of the time-step study) the law would be evaluated at every
plant step, a faster controller than the original's; this system holds it instead.

A ``ZeroOrderHold`` cannot: its output is the value sampled at the *previous* sample
time, so at a sample instant the plant (updated at the same instant) would use the old
torque, a delay of one period. Here the output is the fresh input at the sample
instants t = k · period and the stored sample between them:

    torque_out(t) = torque_in(t)          if t is a multiple of the period
                    torque_in(t_k)        for t_k < t < t_k + period

so the plant steps starting at t_k, t_k + h, ... all see the torque of the state at
t_k, as in the original. A Python system (~20-30 us a plant step); the scene adds it
only when the plant step is finer than the period.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class TorqueHold(LeafSystem):
    """Holds a vector input for ``period`` seconds, sampled at t = k · period.

    .. pydrake_system::

        name: TorqueHold
        input_ports:
        - torque
        output_ports:
        - held_torque

    Args:
        size: the vector's size (9: the motors' torques, N·m).
        period: the hold period (s), e.g. the original's 4 ms control step.
        step: the plant's time step (s); ``period`` must be a multiple of it.

    The sample is taken by an *unrestricted* update at every plant step (kept only at
    the sample instants), with the plant's own period and offset. A plant with sampled
    output ports (Drake's default) steps by an unrestricted update, and Drake applies
    unrestricted updates before discrete ones at the same instant: a discrete-update
    hold would sample the state after the step (measured: it then equals no hold at
    all). As an unrestricted update it is simultaneous with the plant's step and reads
    the same pre-step Context (tested: tests/systems/test_torque_hold.py).
    """

    def __init__(self, size: int, period: float, step: float):
        super().__init__()
        if not (0 < step <= period and np.isfinite(period)):
            raise ValueError(f"TorqueHold: need 0 < step ({step!r}) <= period ({period!r})")
        if not self._Multiple(period / step):
            raise ValueError(f"TorqueHold: period {period!r} is not a multiple of step {step!r}")
        self._period = float(period)
        self._input = self.DeclareVectorInputPort("torque", size)
        self._held = self.DeclareDiscreteState(size)
        self.DeclarePeriodicUnrestrictedUpdateEvent(float(step), 0.0, self._Sample)
        self.DeclareVectorOutputPort("held_torque", size, self._Output)

    @staticmethod
    def _Multiple(ratio: float) -> bool:
        return abs(ratio - round(ratio)) < 1e-6

    def _AtSample(self, time: float) -> bool:
        return self._Multiple(time / self._period)

    def _Sample(self, context, state) -> None:
        if self._AtSample(context.get_time()):
            state.get_mutable_discrete_state().set_value(self._held, self._input.Eval(context))

    def _Output(self, context, output: BasicVector) -> None:
        if self._AtSample(context.get_time()):
            output.SetFromVector(self._input.Eval(context))
        else:
            output.SetFromVector(context.get_discrete_state(self._held).value())
