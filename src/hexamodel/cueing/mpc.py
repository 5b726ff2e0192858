"""Model-predictive motion cueing: the platform's motion chosen by optimisation over a horizon.

:class:`MpcCueing` has the interface of :class:`~hexamodel.cueing.pipeline.MotionCueing`
(``step``, ``run``, ``reset``) and returns an :class:`MpcResult`, a
:class:`~hexamodel.cueing.pipeline.CueingResult` with more fields (``fallback``,
``solve_time``, ``iterations``, ``blend``). CasADi (``pip install "hexamodel[mpc]"``) is
imported only when an :class:`MpcCueing` is built (by :mod:`hexamodel.cueing.mpc_problem`).
Its parameters are :class:`~hexamodel.cueing.mpc_parameters.MpcParameters`, its results
:mod:`hexamodel.cueing.mpc_result`'s (both importable from here too).

**Model.** The pose relative to neutral ``q = [x, y, z, roll, pitch, yaw]`` is a double
integrator whose Euler-angle acceleration ``u = q''`` is the control, held over each interval;
its outputs are the cues of :func:`hexamodel.cueing.cues.pilot_cues` (specific force and
angular rate at the pilot's head, aircraft body axes): gravity enters through the cab's
attitude, so tilt coordination is not a channel of its own.

**Horizon.** ``N = horizon`` intervals on a grid fixed in time: the intervals are
``round(step / dt)`` samples long and the first runs from now to the next grid point, so the
plan of one sample, shifted, is a plan of the next one (see the terminal condition).

**Reference.** The aircraft's motion scaled by the MPC's own gains (``scale_force``,
``scale_rate``; 1 = as flown), its specific force's onset kept by a high-pass where
``onset_time_force`` asks (by default nowhere), predicted over the horizon
(``prediction``, see :mod:`hexamodel.cueing.mpc_reference`): held, decaying toward rest,
extrapolated by its current rate of change (estimated from past samples) and decaying, or the
known future.

**Cost.** Over the horizon, the squared error of the cue (``tracking="physical"``) or of the
*perceived* cue (``"perceived"``, the default: the otolith and canal models of
:mod:`hexamodel.cueing.perception` in the prediction model, started from the pilot's current
perception of the cues and of the aircraft), plus the washout terms (pose, velocity,
acceleration, the change of acceleration from the last sample and from one interval to the
next) and a terminal pose cost.

**Constraints** at points fixed in time (every node after the current one and the middle
of the first ``checked_middles`` intervals): leg lengths inside the stroke less
``washout.stroke_margin + backoff``, leg speeds within ``max_velocity (1 - speed_backoff)``,
the combined tilt within its limit, the accelerations within ``max_acceleration`` and
``max_angular_acceleration``; and the **terminal condition**: from the last node the platform
can stop along a straight line in pose space under the constant-deceleration law
``u = -2 v / (h + braking_time)`` — the points of that braking segment (halfway and at the
stopping point ``q + v braking_time / 2``) satisfy the node constraints and the deceleration
is within the acceleration limits. That law keeps the stopping point where it is and shrinks
the velocity by ``(T_b - h) / (T_b + h)`` per interval, so it maps the terminal set into
itself: appended to a feasible plan, it is a feasible plan for the next grid point
(recursive feasibility, see ``docs/mpc.md``).

**Solver.** Real-time iteration (:mod:`hexamodel.cueing.mpc_problem`): one dense QP per
sample, the problem linearised about the shifted plan of the last sample, Gauss-Newton
Hessian, warm started; a maintained QP solver through CasADi's conic interface.

**Watchdog.** The classical washout runs alongside. A sample whose QP fails or takes longer
than ``budget`` keeps following the previous, feasible plan (for up to ``fallback_hold`` s),
and then blends into the classical command over ``fallback_blend`` s, so that a fallback
never jumps; such samples are flagged in ``fallback``. The next successful solve starts from
the state the command left, so the return is continuous too. With ``budget=0`` no solve is
attempted and the result is :class:`MotionCueing`'s exactly. The command always passes the
safety layer (:func:`~hexamodel.cueing.safety.limit_command`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hexamodel import _validate
from hexamodel.cueing.cues import pilot_cues
from hexamodel.cueing.mpc_parameters import SOLVERS, TRACKINGS, MpcParameters
from hexamodel.cueing.mpc_reference import OnsetFilter, PerceptionState, RateFilter, predict
from hexamodel.cueing.mpc_result import MpcPlan, MpcResult, stack_results
from hexamodel.cueing.mpc_tilt_coordination import TiltCoordination, tilt_cost
from hexamodel.cueing.mpc_tilt_rate import slacks_for, with_tilt_rate_slacks
from hexamodel.cueing.pipeline import CueingResult, MotionCueing
from hexamodel.cueing.safety import limit_command
from hexamodel.cueing.washout import WashoutOutput
from hexamodel.model.washout_parameters import WashoutParameters

if TYPE_CHECKING:
    from hexamodel.cueing.perception import PerceptionParameters
    from hexamodel.model.platform import Platform

#: Re-exported: the parameters, the QP solvers and trackings they accept, the results.
__all__ = ["SOLVERS", "TRACKINGS", "MpcCueing", "MpcParameters", "MpcPlan", "MpcResult"]


class MpcCueing:
    """Model-predictive motion cueing for ``platform`` (see the module docstring).

    Parameters
    ----------
    platform : Platform
    parameters : WashoutParameters, optional
        The pilot's station, the stroke margin, the tilt limit (unless ``mpc.tilt_limit``)
        and the classical fallback's filters.
    dt : float
        Sampling step [s], > 0; :meth:`step` may change it between samples.
    mpc : MpcParameters, optional
    reference : callable, optional
        ``reference(force, rate) -> (force, rate)``, each (3,) in aircraft body axes, applied
        to today's scaled motion before it is predicted (not with ``"preview"``);
        stateful hooks are reset by :meth:`reset` if they have a ``reset`` method.
    cache_dir : path, optional
        Where ``mpc.compiled`` keeps its libraries; default ``$HEXAMODEL_CACHE`` or
        ``~/.cache/hexamodel``, subfolder ``mpc``.
    perception : PerceptionParameters, optional
        The perception model of ``tracking="perceived"``.

    Raises
    ------
    ImportError
        If CasADi is not installed (``pip install "hexamodel[mpc]"``).
    """

    def __init__(self, platform: Platform, parameters: WashoutParameters | None = None,
                 dt: float = 0.01, mpc: MpcParameters | None = None,
                 reference: Callable[[np.ndarray, np.ndarray],
                                     tuple[np.ndarray, np.ndarray]] | None = None,
                 cache_dir: str | os.PathLike | None = None,
                 perception: PerceptionParameters | None = None) -> None:
        from hexamodel.cueing import mpc_problem

        ca = mpc_problem.import_casadi()
        self.platform = platform
        self.classical = MotionCueing(platform, parameters, dt=dt)
        self.parameters = self.classical.parameters
        self.mpc = MpcParameters() if mpc is None else mpc
        if not isinstance(self.mpc, MpcParameters):
            raise ValueError("mpc must be an MpcParameters")
        if reference is not None and self.mpc.prediction == "preview":
            raise ValueError('reference=: only with mpc.prediction "hold", "decay" or '
                             '"extrapolate"')
        self.reference = reference
        if cache_dir is None:
            cache_dir = Path(os.environ.get("HEXAMODEL_CACHE",
                                            Path.home() / ".cache" / "hexamodel")) / "mpc"
        self.cache_dir = Path(cache_dir)
        self.dt = _validate.positive("dt", dt)
        self._margin = self.classical._margin
        m = self.mpc
        self._rest = np.array([0.0, 0.0, -platform.gravity, 0.0, 0.0, 0.0])
        self._scale = np.array(m.scale_force + m.scale_rate)
        self._decay = np.array(m.prediction_time_force + m.prediction_time_rate)
        self._u_max = np.array(m.max_acceleration + m.max_angular_acceleration)
        self._extrapolation = np.array(m.extrapolation_time_force + m.extrapolation_time_rate)
        self._onset = OnsetFilter(m.onset_time_force, dt)
        self._rate = RateFilter(m.extrapolation_filter_time, dt)
        self._cue_perception = PerceptionState(dt, perception)
        self._aircraft_perception = PerceptionState(dt, perception)
        self._check_braking_time()  # before the problem is built: a bad value fails at once
        self._build(ca)
        # The coordinated roll and pitch each stop a tenth inside the tilt rows' bound, so a
        # force along one axis never pulls the plan onto the constraint. (Along both at once
        # the target may lie beyond the octagon's diagonal rows; the washout's _tilt_target,
        # which shortens the force keeping its direction, would not: not yet shared.)
        washout = self.parameters
        lowpass = (2.0 * washout.tilt_damping / washout.tilt_break
                   if m.tilt_coordination_time is None else m.tilt_coordination_time)
        self._coordination = TiltCoordination(lowpass, dt, platform.gravity,
                                              0.9 * self._bounds.tilt)
        self.reset()

    # -- construction -----------------------------------------------------------------------

    def _build(self, ca: Any) -> None:
        from hexamodel.cueing import mpc_problem as problem
        from hexamodel.cueing.mpc_qp import qp_solver

        m, p, platform = self.mpc, self.parameters, self.platform
        actuator = platform.actuator
        margin = p.stroke_margin + m.backoff
        self._bounds = problem.Bounds(
            actuator.min_length + margin, actuator.max_length - margin,
            actuator.max_velocity * (1.0 - m.speed_backoff),
            (p.tilt_limit if m.tilt_limit is None else m.tilt_limit) * problem.OCTAGON)
        function = problem.linearisation(ca, platform, np.asarray(p.pilot_station, float),
                                         m.horizon, m.checked_middles, m.braking_time)
        self._linearise = (problem.CompiledEvaluator(ca, function, m.horizon, self.cache_dir)
                           if m.compiled else problem.Evaluator(function, m.horizon))
        N = m.horizon
        points = problem.checked_points(N, m.checked_middles)
        self._node_rows = problem.NODE_ROWS
        self._rows = problem.NODE_ROWS * points + problem.TERMINAL_ROWS + problem.NU
        # the soft tilt-rate limit: a slack per stage for roll and pitch, two rows each
        self._slacks = 2 * N if m.weight_tilt_rate > 0.0 else 0
        self._qp = qp_solver(m.solver, problem.NU * N + self._slacks,
                             self._rows + 2 * self._slacks, m.max_iterations, m.tolerance)
        self._weights = problem.Weights(
            np.array(m.weight_force + m.weight_rate),
            np.array(m.weight_position + m.weight_attitude + m.weight_velocity
                     + m.weight_angular_velocity),
            np.array(m.weight_acceleration + m.weight_angular_acceleration),
            m.weight_terminal * np.array(m.weight_position + m.weight_attitude),
            m.weight_jerk)
        # What a plan's constraints may be off by before another Gauss-Newton step is taken
        # (the linearisation's error): the backoff [m] for a leg's length, the speed kept in
        # reserve [m/s] for its speed, a milliradian for the tilt's rows (exact: linear).
        node = np.concatenate([np.full(6, max(m.backoff, 1e-6)),
                               np.full(6, max(actuator.max_velocity * m.speed_backoff, 1e-6)),
                               np.full(problem.TILT_ROWS, 1e-3)])
        self._tolerance = np.tile(node, points + len(problem.BRAKING_POINTS))
        self._u_bound = np.tile(self._u_max, N)
        self._trust = np.tile(self._u_max * m.trust_region, N)
        self._perception_model = None
        if m.tracking == "perceived":
            state = self._cue_perception
            self._perception_model = (state._A, state._B, state._C, state._D)
        self._condensings: dict[tuple[int, float], Any] = {}
        self._problem = problem
        self._tilt_rate_limit = (p.tilt_rate_limit if m.tilt_rate_limit is None
                                 else m.tilt_rate_limit)

    @property
    def qp_size(self) -> tuple[int, int]:
        """``(unknowns, rows)`` of the QP solved at each sample: the accelerations over the
        horizon (and the tilt-rate limit's slacks), the constraint rows besides their bounds."""
        return self._qp.variables, self._qp.rows

    def _grid(self) -> int:
        """Samples per interval of the horizon."""
        return max(1, int(round(self.mpc.step / self.dt)))

    @property
    def _end_speed(self) -> np.ndarray:
        """(6,): the largest velocity at the horizon's end from which the braking law's
        deceleration ``2 v / (h + T_b)`` is within the acceleration bounds."""
        return self._u_max * 0.5 * (self._grid() * self.dt + self.mpc.braking_time)

    def _check_braking_time(self) -> float:
        """The horizon's interval at the current step [s]; ValueError if ``braking_time`` is
        shorter."""
        h = self._grid() * self.dt
        if self.mpc.braking_time < h * (1.0 - 1e-9):
            raise ValueError(f"mpc.braking_time = {self.mpc.braking_time} s must be at "
                             f"least one interval of the horizon ({h:g} s)")
        return h

    def _condensing(self, phase: int):
        samples = self._grid()
        key = (phase, self.dt)
        found = self._condensings.get(key)
        if found is None:
            h = self._check_braking_time()  # the step may have changed since
            if len(self._condensings) > 4 * samples + 8:
                self._condensings.clear()
            found = self._problem.Condensing((samples - phase) * self.dt, h, self.mpc.horizon,
                                             self._weights, self._perception_model,
                                             self.mpc.physical_share, self._bounds,
                                             self.mpc.checked_middles)
            self._condensings[key] = found
        return found

    # -- running ----------------------------------------------------------------------------

    def reset(self) -> None:
        """Back to rest at neutral (the fallback washout, the plan and the perception too)."""
        self.classical.reset()
        N = self.mpc.horizon
        self._state = np.zeros(12)
        self._u_prev = np.zeros(6)
        self._phase = 0
        self._plan = np.zeros((N, 6))     # the plan (or the guess): controls over the horizon
        self._end_velocity = np.zeros(6)  # the plan's velocity at its last node
        self._plan_valid = False
        self._qp.reset()
        self._failing = 0.0               # time since the last fresh solution [s]
        self._blend = 0.0
        self._onset.reset()
        self._rate.reset()
        self._coordination.reset()
        self._tilt_targets = (np.zeros((N, 2)) if self.mpc.weight_tilt_coordination > 0.0
                              else None)
        self._cue_perception.reset()
        self._aircraft_perception.reset()
        if self.reference is not None and hasattr(self.reference, "reset"):
            self.reference.reset()

    def at_bounds(self, result: CueingResult, length: float = 1e-3, speed: float = 0.01,
                  tilt: float = 1e-3) -> np.ndarray:
        """Where the command reaches one of the optimisation's constraints, per sample.

        A leg within ``length`` [m] of its end of the tightened stroke, a leg speed within
        the fraction ``speed`` of its bound, or roll, pitch or a diagonal of them within
        ``tilt`` [rad] of the tilt's octagon: where the MPC is then constrained (and its
        response no longer linear).

        Parameters
        ----------
        result : CueingResult
            Of this cueing, time first (pose and velocity (T, 6)).

        Returns
        -------
        (T,) bool
        """
        from hexamodel.cueing import mpc_problem as problem

        b = self._bounds
        pose = np.atleast_2d(result.pose)
        absolute = self.platform.absolute_pose(pose)
        lengths = self.platform.inverse_kinematics(absolute)
        speeds = self.platform.leg_velocities(absolute, np.atleast_2d(result.velocity))
        rows = np.abs(problem.tilt_rows(absolute[:, 3], absolute[:, 4]))
        return (np.any((lengths <= b.low + length) | (lengths >= b.high - length), axis=-1)
                | np.any(np.abs(speeds) >= b.speed * (1.0 - speed), axis=-1)
                | np.any(rows >= b.tilt - tilt, axis=-1))

    def scaled_reference(self, specific_force: np.ndarray,
                         angular_rate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The aircraft's motion scaled by ``mpc.scale_force`` and ``mpc.scale_rate``.

        Parameters
        ----------
        specific_force, angular_rate : array_like, shape (..., 3)
            ``f = a - g`` [m/s²] and ``p, q, r`` [rad/s], aircraft body axes.

        Returns
        -------
        force, rate : numpy.ndarray, shape (..., 3)
            ``K_f (f - f_rest) + f_rest`` with ``f_rest = (0, 0, -g)``, and ``K_w [p, q, r]``.
        """
        stacked = np.concatenate([np.asarray(specific_force, dtype=float),
                                  np.asarray(angular_rate, dtype=float)], axis=-1)
        scaled = self._rest + self._scale * (stacked - self._rest)
        return scaled[..., :3], scaled[..., 3:]

    def plan(self) -> MpcPlan:
        """The current plan (see :class:`MpcPlan`)."""
        c = self._condensing(self._phase)
        nodes = (c.Phi_n2 @ self._state + c.G_n2 @ self._plan.reshape(-1)).reshape(-1, 12)
        return MpcPlan(np.concatenate([[0.0], np.cumsum(c.steps)]),
                       np.vstack([self._state, nodes]), self._plan.copy(), self._plan_valid)

    def perceived(self) -> tuple[np.ndarray, np.ndarray]:
        """The pilot's perception at the last sample, ``(cue, aircraft)``, each (6,)
        ``[f_x, f_y, f_z, p, q, r]`` (force as deviation from rest): what
        :func:`~hexamodel.cueing.perception.perceive` gives for the cues and for the scaled
        aircraft motion so far (zeros before the first sample)."""
        cue, aircraft = self._cue_perception, self._aircraft_perception
        return (cue.output(cue.state, np.zeros(6) if cue._input is None else cue._input),
                aircraft.output(aircraft.state,
                                np.zeros(6) if aircraft._input is None else aircraft._input))

    def _reference_now(self, force: np.ndarray, rate: np.ndarray) -> np.ndarray:
        ref_force, ref_rate = self.scaled_reference(force, rate)
        ref_force = self._rest[:3] + self._onset.update(ref_force - self._rest[:3])
        if self.reference is not None:
            ref_force, ref_rate = self.reference(ref_force, ref_rate)
        now = np.concatenate([ref_force, ref_rate])
        if self.mpc.prediction == "extrapolate":
            self._rate.update(now - self._rest)  # past samples only: causal
        return now

    def _linearised(self, condensing, plan: np.ndarray) -> tuple:
        """The stage linearisations about ``plan`` (N, 6) from the current state, and the
        plan's largest violation of the constraints as a multiple of what each may be off
        by (:attr:`_tolerance`; <= 1: close enough, <= 0: feasible)."""
        c, N = condensing, self.mpc.horizon
        x0, flat = self._state, plan.reshape(-1)
        nodes = (c.Phi_c2 @ x0 + c.G_c2 @ flat).reshape(-1, 12)
        mids = (c.Phi_m2 @ x0 + c.G_m2 @ flat).reshape(N, 12)
        out = self._linearise(mids, plan, nodes)
        values = np.concatenate([out[3].reshape(-1), out[5]])
        end = nodes[N - 1, 6:]
        excess = np.maximum(c.low - values, values - c.high)
        violation = max(float(np.max(excess / self._tolerance)),
                        float(np.max((np.abs(end) - self._end_speed)
                                     / (self._end_speed * 1e-3))))
        return out, violation

    def _qp_data(self, condensing, plan: np.ndarray, linearised: tuple,
                 reference: np.ndarray):
        """The QP ``min 1/2 U'HU + g'U, lba <= A U <= uba`` linearised about ``plan``, and
        what the tilt-rate limit's slacks need (:mod:`~hexamodel.cueing.mpc_tilt_rate`): the
        stages' roll and pitch cue rates, their Jacobian, the aircraft's rates and each
        slack's weight, or None with ``weight_tilt_rate`` 0."""
        c, N = condensing, self.mpc.horizon
        x0, flat = self._state, plan.reshape(-1)
        y, Yx, Yu, con, Cx, ter, Tx = linearised
        J = Yx @ c.G_m                                          # (N, 6, 6N)
        index = np.arange(N)
        J.reshape(N, 6, N, 6)[index, :, index, :] += Yu
        J = J.reshape(6 * N, 6 * N)
        error = (y - reference).reshape(-1)
        z0 = (self._cue_perception.coasted() - self._aircraft_perception.coasted()).reshape(-1)
        QJ = c.Q @ J
        H = c.H_fixed + J.T @ QJ
        g = J.T @ (c.P_z @ z0 + c.Q @ error - QJ @ flat) + c.K_x @ x0 + c.K_u @ self._u_prev
        if self._tilt_targets is not None:
            rows = (12 * np.arange(N)[:, None] + np.array([3, 4])).reshape(-1)
            H, g = tilt_cost(H, g, c.G_m2[rows], c.Phi_m2[rows] @ x0,
                             self._tilt_targets.reshape(-1),
                             self.mpc.weight_tilt_coordination * np.repeat(c.steps, 2))
        tilt = None
        if self._slacks:
            rows = (6 * np.arange(N)[:, None] + np.array([3, 4])).reshape(-1)
            tilt = (y.reshape(-1)[rows], J[rows], np.asarray(reference).reshape(-1)[rows],
                    self.mpc.weight_tilt_rate * np.repeat(c.steps, 2))
        A = np.empty((self._rows, 6 * N))
        nodes_rows = c.G_c.shape[0] * self._node_rows
        A[:nodes_rows] = (Cx @ c.G_c).reshape(nodes_rows, 6 * N)
        A[nodes_rows:-6] = Tx @ c.G_n[-1]
        A[-6:] = c.G_n[-1][6:]
        shift = A[:-6] @ flat - np.concatenate([con.reshape(-1), ter])
        free = (c.Phi_n[-1] @ x0)[6:]
        lba = np.concatenate([c.low + shift, -self._end_speed - free])
        uba = np.concatenate([c.high + shift, self._end_speed - free])
        return H, g, A, lba, uba, tilt

    def _solve(self, condensing, reference: np.ndarray):
        """``(U (N, 6) or None, seconds, iterations)``: Gauss-Newton SQP steps from the
        shifted plan, one QP each, until the plan keeps the constraints to within the
        backoff (most samples: one) or ``sqp_iterations`` are done."""
        start = time.perf_counter()
        plan, iterations = self._plan, 0
        linearised, violation = self._linearised(condensing, plan)
        # Feasibility first: where no step brings the plan within its margins, the least
        # violating of the plans seen stands (the shifted plan included), not the last one:
        # near a constraint whose linearisation overestimates the room (the tilt's cone, a
        # leg's length), a step can slide along it and end further outside.
        best = (violation, plan)
        for step in range(self.mpc.sqp_iterations):
            H, g, A, lba, uba, tilt = self._qp_data(condensing, plan, linearised, reference)
            flat = plan.reshape(-1)
            low, high = -self._u_bound, self._u_bound
            if step > 0:  # a correction: near the plan, where its linearisation holds
                low = np.maximum(low, flat - self._trust)
                high = np.minimum(high, flat + self._trust)
            start_point = flat
            if tilt is not None:
                cue, jacobian, flown, weights = tilt
                limit = self._tilt_rate_limit
                H, g, A, lba, uba, low, high = with_tilt_rate_slacks(
                    H, g, A, lba, uba, low, high, cue, jacobian, flat, flown, limit, weights)
                start_point = np.concatenate([flat, slacks_for(cue, flown, limit)])
            U, count = self._qp.solve(H, g, A, lba, uba, low, high)
            iterations += count
            if U is None and step == 0:
                # Restoration: the rows the plan violates may not get worse but need not be
                # met at once, so the plan itself is feasible and the QP has a solution.
                now = A @ start_point
                U, count = self._qp.solve(H, g, A, np.minimum(lba, now), np.maximum(uba, now),
                                          low, high)
                iterations += count
            if U is not None:
                U = U[:flat.size]  # without the slacks
            if U is None or not np.all(np.isfinite(U)):
                if step == 0:
                    return None, time.perf_counter() - start, iterations
                break  # a correction failed: the last step's plan stands
            plan = U.reshape(self.mpc.horizon, 6)
            linearised, violation = self._linearised(condensing, plan)
            if violation <= 1.0:
                break
            if violation < best[0]:
                best = (violation, plan)
        else:
            plan = best[1]
        elapsed = time.perf_counter() - start
        budget = self.mpc.budget
        if budget is not None and elapsed > budget:
            return None, elapsed, iterations
        return plan, elapsed, iterations

    def step(self, specific_force: np.ndarray, angular_rate: np.ndarray,
             dt: float | None = None, preview: np.ndarray | None = None) -> MpcResult:
        """One sample.

        Parameters
        ----------
        specific_force, angular_rate : (3,)
            Aircraft body axes, SI.
        dt : float, optional
            Time since the previous sample (default: the current step, which it replaces).
        preview : (M, 6), optional
            ``prediction="preview"``: the aircraft's motion ``[f, omega]`` (unscaled) at the
            next ``M`` samples.

        Returns
        -------
        MpcResult
            Shapes (6,), (), (3,).
        """
        if dt is not None and dt != self.dt:
            self.dt = _validate.positive("dt", dt)
            self._onset.set_step(self.dt)
            self._rate.set_step(self.dt)
            self._coordination.set_step(self.dt)
            self._cue_perception.set_step(self.dt)
            self._aircraft_perception.set_step(self.dt)
        force = np.asarray(specific_force, dtype=float)
        rate = np.asarray(angular_rate, dtype=float)
        if force.shape != (3,) or rate.shape != (3,):
            raise ValueError("specific_force and angular_rate must have shape (3,)")
        classical = self.classical.step(force, rate, self.dt)
        now = self._reference_now(force, rate)
        if self.mpc.budget == 0.0:
            return self._finish(classical, None, classical, now, 0.0, 0, 1.0, True)
        condensing = self._condensing(self._phase)
        future = None
        if self.mpc.prediction == "preview":
            if preview is None:
                raise ValueError('mpc.prediction "preview": step() needs preview=')
            future = self._rest + self._scale * (np.asarray(preview, float).reshape(-1, 6)
                                                  - self._rest)
            future[:, :3] = self._rest[:3] + self._onset.ahead(future[:, :3]
                                                               - self._rest[:3])
        reference = predict(self.mpc.prediction, now, self._rest, condensing.tau,
                            self._decay, self.dt, future, self._rate.rate, self._extrapolation)
        if self._tilt_targets is not None:
            self._coordination.update(now[:2] - self._rest[:2])
            self._tilt_targets = self._coordination.targets(reference[:, :2] - self._rest[:2],
                                                            condensing.tau)
        plan, elapsed, iterations = self._solve(condensing, reference)
        if plan is not None:
            self._plan = plan
            self._end_velocity = (condensing.Phi_n[-1] @ self._state
                                  + condensing.G_n[-1] @ plan.reshape(-1))[6:]
            self._plan_valid = True
            self._failing, self._blend = 0.0, 0.0
            return self._finish(classical, plan[0], None, now, elapsed, iterations, 0.0, False)
        # No fresh solution: the previous plan, then a blend into the classical command.
        self._failing += self.dt
        if not self._plan_valid:
            self._blend = 1.0
        elif self._failing > self.mpc.fallback_hold + 1e-12:
            blend = self.mpc.fallback_blend
            self._blend = 1.0 if blend == 0.0 else min(1.0, self._blend + self.dt / blend)
        if self._blend >= 1.0:
            self._plan_valid = False
            return self._finish(classical, None, classical, now, elapsed, iterations, 1.0,
                                True)
        return self._finish(classical, self._plan[0], classical, now, elapsed, iterations,
                            self._blend, True)

    def _finish(self, classical: CueingResult, control: np.ndarray | None,
                other: CueingResult | None, now: np.ndarray, elapsed: float, iterations: int,
                blend: float, fallback: bool) -> MpcResult:
        """The command of this sample: the MPC's plan (``control`` from the current state),
        the classical ``other``, or their blend; then the safety layer, the cues, the state,
        the perception and the plan's shift."""
        if control is None:
            result = other
        else:
            pose, velocity = self._state[:6].copy(), self._state[6:].copy()
            acceleration = np.asarray(control, dtype=float).copy()
            demand = WashoutOutput(pose, velocity, acceleration)
            if blend > 0.0:
                pose = (1.0 - blend) * pose + blend * other.pose
                velocity = (1.0 - blend) * velocity + blend * other.velocity
                acceleration = (1.0 - blend) * acceleration + blend * other.acceleration
            result = self._command(demand, pose, velocity, acceleration)
        h = self.dt
        pose, velocity, acceleration = result.pose, result.velocity, result.acceleration
        self._state = np.concatenate([pose + h * velocity + 0.5 * h * h * acceleration,
                                      velocity + h * acceleration])
        self._u_prev = np.asarray(acceleration, dtype=float).copy()
        cue = np.concatenate([result.cue_specific_force, result.cue_angular_rate])
        self._cue_perception.update(cue - self._rest)
        self._aircraft_perception.update(now - self._rest)
        self._advance()
        return MpcResult(**{f.name: getattr(result, f.name)
                            for f in dataclasses.fields(CueingResult)},
                         fallback=np.asarray(fallback), solve_time=np.asarray(elapsed),
                         iterations=np.asarray(iterations), blend=np.asarray(blend))

    def _command(self, demand: WashoutOutput, pose: np.ndarray, velocity: np.ndarray,
                 acceleration: np.ndarray) -> CueingResult:
        """The safety layer and the cues of a command: in C where the classical washout runs
        in C (the same functions, checked against numpy when it was built), else numpy."""
        compiled = self.classical._compiled
        if compiled is None:
            command = limit_command(self.platform, pose, velocity, acceleration,
                                    self._margin, validate=False)
            cue_force, cue_rate = pilot_cues(self.platform, command.pose, command.velocity,
                                             command.acceleration,
                                             self.parameters.pilot_station)
            return CueingResult(demand, command.pose, command.velocity,
                                command.acceleration, command.scale, command.limited,
                                cue_force, cue_rate)
        limited, scale = compiled.limit(np.concatenate([pose, velocity, acceleration]))
        cue = compiled.cues(limited)
        return CueingResult(demand, limited[:6], limited[6:12], limited[12:],
                            np.asarray(scale), np.asarray(scale < 1.0), cue[:3], cue[3:])

    def _advance(self) -> None:
        """One sample on along the grid; at a grid point the plan moves on one interval and
        the braking law is appended (the shifted plan of the terminal condition)."""
        self._phase += 1
        samples = self._grid()
        if self._phase < samples:
            return
        self._phase = 0
        h, brake = samples * self.dt, self.mpc.braking_time
        # (clipped: the QP's soft rows may leave the end velocity a hair above its bound)
        appended = np.clip(-2.0 * self._end_velocity / (h + brake), -self._u_max, self._u_max)
        self._plan = np.vstack([self._plan[1:], appended[None, :]])
        self._end_velocity = self._end_velocity * (brake - h) / (brake + h)

    def run(self, specific_force: np.ndarray, angular_rate: np.ndarray,
            progress: Callable[[int, int], object] | None = None) -> MpcResult:
        """A series: inputs of shape (T, 3), time first, at the step ``dt``; :meth:`step`
        applied in turn, continuing from the current state (``"preview"``: each sample
        previews the rest of the series). ``progress(done, total)`` is called now and then
        and at the end. Shapes of :class:`MpcResult`."""
        force = np.asarray(specific_force, dtype=float)
        rate = np.asarray(angular_rate, dtype=float)
        if force.ndim != 2 or force.shape[1] != 3 or rate.shape != force.shape:
            raise ValueError(
                f"specific_force and angular_rate must both have shape (T, 3), got "
                f"{force.shape} and {rate.shape}")
        total = force.shape[0]
        motion = np.concatenate([force, rate], axis=1)
        ahead = int(math.ceil(self.mpc.horizon * self._grid() + 1))
        every = max(1, total // 200)
        samples = []
        with _one_blas_thread():
            for k in range(total):
                preview = (motion[k + 1:k + 1 + ahead] if self.mpc.prediction == "preview"
                           else None)
                samples.append(self.step(force[k], rate[k], preview=preview))
                if progress is not None and ((k + 1) % every == 0 or k + 1 == total):
                    progress(k + 1, total)
        if progress is not None and total == 0:
            progress(0, 0)
        return stack_results(samples)


@contextlib.contextmanager
def _one_blas_thread():
    """BLAS on one thread while the MPC runs: its matrices are small, and threads that wait
    on a loaded machine cost more than they give."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - threadpoolctl comes with the mpc extra
        yield
        return
    with threadpool_limits(limits=1, user_api="blas"):
        yield
