"""The MPC's quadratic program at one sample (real-time iteration), built with CasADi.

The platform's pose relative to neutral is a double integrator (state ``x = [q, q']``, control
``u = q''`` held over each interval), so the states over the horizon are exact linear
functions of the controls, ``X = Phi x0 + G U``: the program is *condensed* onto the controls
``U`` (``6 N`` unknowns) without approximation. What is nonlinear — the cues at the pilot's
head (rotations, gravity through the tilt) and the legs (lengths, speeds) — is linearised
once per sample about the plan of the previous sample (shifted), and the cost is the
Gauss-Newton approximation of the squared cue errors: one quadratic program per sample,
warm started, solved by a maintained QP solver through CasADi's ``conic`` interface (the
real-time iteration of Diehl, Bock and Schlöder).

One CasADi function evaluates every stage's cues, constraints and their Jacobians at once
(mapped over the stages; generated as C and compiled with ``gcc -O2`` when asked, cached by a
hash of the code); the condensing is numpy, on matrices computed once per position of the
current sample within the grid (:class:`Condensing`).

This module and :mod:`hexamodel.cueing.mpc` are the only ones that import CasADi, and only when
a problem is built.
"""

from __future__ import annotations

import ctypes
import hashlib
import math
import os
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hexamodel.cueing.discretisation import first_order_hold

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform

NX, NU, NY = 12, 6, 6          # state [q, q'], control q'', cue [f, omega]
#: The tilt's rows at each point: roll, pitch and the two diagonals ``(roll +- pitch)/sqrt 2``,
#: each within ``Bounds.tilt`` -- a regular octagon inscribed in the circle of the tilt
#: limit. Linear in the angles, so their linearisation is exact: the combined tilt's cone
#: ``acos(cos roll cos pitch)``, linearised, overestimates the room beside it, and a plan
#: pulled along it by the cost ends outside (3.3 degrees on the aggressive input with
#: perceived tracking) however many Gauss-Newton steps it takes.
TILT_ROWS = 4
NODE_ROWS = 12 + TILT_ROWS     # per point: 6 leg lengths, 6 leg speeds, the tilt's rows
#: The octagon's inradius as a fraction of the tilt limit (its circumradius).
OCTAGON = math.cos(math.pi / 8.0)
#: The braking segment's points checked by the terminal condition (fractions of the way to
#: the stopping point).
BRAKING_POINTS = (0.5, 1.0)
TERMINAL_ROWS = len(BRAKING_POINTS) * NODE_ROWS


def checked_points(horizon: int, middles: int) -> int:
    """How many points' constraints are checked: the ``N`` nodes after now and the middles
    of the first ``middles`` intervals of the grid, where the plan is executed (fixed in
    time, like the nodes: where the first interval's middle has passed, its rows are left
    unbounded)."""
    return horizon + middles


@dataclass(frozen=True)
class Bounds:
    """The constraints' numbers: leg length ``[low, high]`` [m], leg speed ``speed`` [m/s],
    ``tilt`` [rad]: the most each of roll, pitch and ``(roll +- pitch) / sqrt 2`` may be (the
    octagon inscribed in the tilt limit, ``limit * OCTAGON``)."""

    low: float
    high: float
    speed: float
    tilt: float

    def node(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of one node's rows."""
        return (np.concatenate([np.full(6, self.low), np.full(6, -self.speed),
                                np.full(TILT_ROWS, -self.tilt)]),
                np.concatenate([np.full(6, self.high), np.full(6, self.speed),
                                np.full(TILT_ROWS, self.tilt)]))


def tilt_rows(roll, pitch):
    """Roll, pitch and ``(roll +- pitch) / sqrt 2`` (numbers, arrays or CasADi symbols), in
    the last axis for arrays: the tilt's rows of :data:`NODE_ROWS`."""
    diagonal = 1.0 / math.sqrt(2.0)
    rows = (roll, pitch, diagonal * (roll + pitch), diagonal * (roll - pitch))
    if isinstance(roll, np.ndarray):
        return np.stack(rows, axis=-1)
    return rows


# -- the CasADi model ------------------------------------------------------------------------

def import_casadi() -> Any:
    """CasADi, or an ImportError naming the extra."""
    try:
        import casadi
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise ImportError('MpcCueing needs CasADi: pip install "hexamodel[mpc]"') from error
    return casadi


def _rotation(ca: Any, angles: Any) -> tuple[Any, Any, tuple]:
    """``R`` and ``E`` of :mod:`hexamodel.kinematics.rotation` in CasADi."""
    r, p, y = angles[0], angles[1], angles[2]
    cr, sr, cp, sp, cy, sy = ca.cos(r), ca.sin(r), ca.cos(p), ca.sin(p), ca.cos(y), ca.sin(y)
    R = ca.vertcat(
        ca.horzcat(cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        ca.horzcat(sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        ca.horzcat(-sp, cp * sr, cp * cr))
    E = ca.vertcat(ca.horzcat(cy * cp, -sy, 0), ca.horzcat(sy * cp, cy, 0),
                   ca.horzcat(-sp, 0, 1))
    return R, E, (cp, cy, sp, sy)


def _cues(ca: Any, platform: Platform, station: np.ndarray, x: Any, u: Any) -> Any:
    """The cue ``[f, omega]`` (aircraft body axes) of state ``x`` and control ``u``: what
    :func:`hexamodel.cueing.cues.pilot_cues` computes."""
    neutral = platform.neutral_pose
    q, v = x[:6], x[6:]
    R, E, (cp, cy, sp, sy) = _rotation(ca, q[3:] + neutral[3:])
    rates = v[3:]
    dp, dy = rates[1], rates[2]
    dE = ca.vertcat(
        ca.horzcat(-sy * cp * dy - cy * sp * dp, -cy * dy, 0),
        ca.horzcat(cy * cp * dy - sy * sp * dp, -sy * dy, 0),
        ca.horzcat(-cp * dp, 0, 0))
    omega = E @ rates
    alpha = E @ u[3:] + dE @ rates
    arm = R @ ca.DM(station)
    head = u[:3] + ca.cross(alpha, arm) + ca.cross(omega, ca.cross(omega, arm))
    force = R.T @ (head + ca.DM([0.0, 0.0, platform.gravity]))
    flip = ca.DM([1.0, -1.0, -1.0])
    return ca.vertcat(flip * force, flip * (R.T @ omega))


def _legs(ca: Any, platform: Platform) -> Any:
    """``legs(q, v)``: the constrained quantities at pose ``q`` moving at ``v``: leg lengths,
    leg speeds ``dl/dq v``, the tilt's rows (:func:`tilt_rows`)."""
    q = ca.SX.sym("q", 6)
    v = ca.SX.sym("v", 6)
    neutral = platform.neutral_pose
    angles = q[3:] + neutral[3:]
    R, _, _ = _rotation(ca, angles)
    position = q[:3] + neutral[:3]
    lengths = ca.vertcat(*[
        ca.norm_2(position + R @ ca.DM(a) - ca.DM(b))
        for a, b in zip(platform.platform_joints, platform.base_joints, strict=True)])
    speeds = ca.jtimes(lengths, q, v)
    return ca.Function("legs", [q, v], [ca.vertcat(lengths, speeds,
                                                   *tilt_rows(angles[0], angles[1]))])


def linearisation(ca: Any, platform: Platform, station: np.ndarray, horizon: int,
                  middles: int, braking_time: float) -> Any:
    """The CasADi function of all stage linearisations, one call per sample.

    ``linearise(XM (12, N), U (6, N), XN (12, P)) -> (y (6, N), Yx (6, 12 N),
    Yu (6, 6 N), c (R, P), Cx (R, 12 P), t (2 R, 1), Tx (2 R, 12))`` (``R = NODE_ROWS``):
    the cues at the intervals' midpoints ``XM`` with their Jacobians, the constraints at the
    ``P =`` :func:`checked_points` points ``XN`` (the nodes after the current one, then the
    middles of the first ``middles`` intervals) with theirs, and the terminal condition at
    the last node: the constraints at the braking segment's points ``q + s v T_b / 2``
    (``s`` in :data:`BRAKING_POINTS`) moving at ``v``.
    """
    x = ca.SX.sym("x", NX)
    u = ca.SX.sym("u", NU)
    y = _cues(ca, platform, station, x, u)
    stage = ca.Function("stage", [x, u], [y, ca.jacobian(y, x), ca.jacobian(y, u)])
    legs = _legs(ca, platform)
    q, v = x[:6], x[6:]
    c = legs(q, v)
    node = ca.Function("node", [x], [c, ca.jacobian(c, x)])
    t = ca.vertcat(*[legs(q + s * 0.5 * braking_time * v, v) for s in BRAKING_POINTS])
    terminal = ca.Function("terminal", [x], [t, ca.jacobian(t, x)])
    XM = ca.MX.sym("XM", NX, horizon)
    U = ca.MX.sym("U", NU, horizon)
    points = checked_points(horizon, middles)
    XN = ca.MX.sym("XN", NX, points)
    ys = stage.map(horizon)(XM, U)
    cs = node.map(points)(XN)
    ts = terminal(XN[:, horizon - 1])
    outputs = [ca.densify(v) for v in (*ys, *cs, *ts)]
    return ca.Function("linearise", [XM, U, XN], outputs,
                       ["XM", "U", "XN"], ["y", "Yx", "Yu", "c", "Cx", "t", "Tx"])


class Evaluator:
    """:func:`linearisation`'s function evaluated on numpy arrays, outputs per stage.

    ``evaluator(XM (N, 12), U (N, 6), XN (P, 12))`` (stage-major rows, i.e. the
    function's column-major inputs) returns ``y (N, 6), Yx (N, 6, 12), Yu (N, 6, 6),
    c (P, R), Cx (P, R, 12), t (2 R,), Tx (2 R, 12)``. Evaluated by CasADi's virtual machine
    (this class), or by the compiled C code (:class:`CompiledEvaluator`).
    """

    def __init__(self, function: Any, horizon: int) -> None:
        self.function = function
        self.horizon = horizon
        self.points = int(function.size2_in(2))

    def __call__(self, XM: np.ndarray, U: np.ndarray, XN: np.ndarray) -> tuple:
        out = self.function(XM.T, U.T, XN.T)
        return _per_stage([np.asarray(v).reshape(-1, order="F") for v in out], self.horizon,
                          self.points)


def _per_stage(flat: list, N: int, P: int) -> tuple:
    """The outputs' column-major values as per-stage arrays (views); ``P`` checked points."""
    y, Yx, Yu, c, Cx, t, Tx = flat
    T = TERMINAL_ROWS
    return (y.reshape(N, NY), Yx.reshape(N, NX, NY).transpose(0, 2, 1),
            Yu.reshape(N, NU, NY).transpose(0, 2, 1), c.reshape(P, NODE_ROWS),
            Cx.reshape(P, NX, NODE_ROWS).transpose(0, 2, 1), t.reshape(T),
            Tx.reshape(NX, T).T)


class CompiledEvaluator(Evaluator):
    """The same, by the C code CasADi generates, compiled once and cached, called through
    :mod:`ctypes` on numpy buffers (CasADi's own Python conversion of matrices costs more
    than the whole evaluation).

    The library is named by a hash of the generated code (a change of platform, parameter
    or CasADi version makes a new one) and written under a temporary name, then renamed, so
    processes building the same library at once never load a partial file.
    """

    def __init__(self, ca: Any, function: Any, horizon: int, cache_dir: Path) -> None:
        super().__init__(function, horizon)
        name = function.name()
        with tempfile.TemporaryDirectory() as scratch:
            source = Path(scratch) / f"mpc_{name}.c"
            generator = ca.CodeGenerator(source.name, {"with_header": False,
                                                       "casadi_int": "long long int"})
            generator.add(function)
            generator.generate(scratch + os.sep)
            code = source.read_bytes()
            digest = hashlib.sha256(code + ca.__version__.encode()).hexdigest()[:20]
            cache_dir.mkdir(parents=True, exist_ok=True)
            library = cache_dir / f"mpc_{name}_{digest}.so"
            if not library.exists():
                partial = cache_dir / f".{library.name}.{os.getpid()}.partial"
                compiler = os.environ.get("CC", "gcc")
                done = subprocess.run([compiler, "-O2", "-fPIC", "-shared", str(source),
                                       "-o", str(partial), "-lm"], capture_output=True,
                                      text=True)
                if done.returncode != 0:
                    raise RuntimeError(f"compiling the MPC's functions with {compiler} "
                                       f"failed:\n{done.stderr[-2000:]}")
                os.replace(partial, library)
        self.path = library
        self._library = ctypes.CDLL(str(library))
        sizes = [ctypes.c_longlong() for _ in range(4)]
        work = getattr(self._library, f"{name}_work")
        work.argtypes = [ctypes.POINTER(ctypes.c_longlong)] * 4
        if work(*[ctypes.byref(size) for size in sizes]) != 0:
            raise RuntimeError("the MPC's compiled functions report no work sizes")
        n_arg, n_res, n_iw, n_w = (int(size.value) for size in sizes)
        self._iw = np.zeros(max(n_iw, 1), dtype=np.int64)
        self._w = np.zeros(max(n_w, 1))
        self._inputs = [np.zeros((horizon, NX)), np.zeros((horizon, NU)),
                        np.zeros((self.points, NX))]
        self._outputs = [np.zeros(function.nnz_out(i)) for i in range(function.n_out())]
        self._arg = (ctypes.c_void_p * max(n_arg, 3))(
            *[a.ctypes.data for a in self._inputs])
        self._res = (ctypes.c_void_p * max(n_res, 7))(
            *[r.ctypes.data for r in self._outputs])
        self._call = getattr(self._library, name)
        self._call.restype = ctypes.c_int
        self._call.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_int]
        checkout = getattr(self._library, f"{name}_checkout", None)
        self._memory = int(checkout()) if checkout is not None else 0
        self._addresses = (ctypes.addressof(self._arg), ctypes.addressof(self._res),
                           self._iw.ctypes.data, self._w.ctypes.data)

    def __call__(self, XM: np.ndarray, U: np.ndarray, XN: np.ndarray) -> tuple:
        for buffer, value in zip(self._inputs, (XM, U, XN), strict=True):
            buffer[...] = value
        if self._call(*self._addresses, self._memory) != 0:
            raise RuntimeError("the MPC's compiled linearisation failed")
        return _per_stage([r.copy() for r in self._outputs], self.horizon, self.points)


# -- the condensing (numpy) -----------------------------------------------------------------

def _double_integrator(h: float) -> tuple[np.ndarray, np.ndarray]:
    eye = np.eye(6)
    A = np.block([[eye, h * eye], [np.zeros((6, 6)), eye]])
    B = np.vstack([0.5 * h * h * eye, h * eye])
    return A, B


@dataclass(frozen=True)
class Weights:
    """Per-unit-time weights of the cost (diagonals): cue ``y`` (6), state ``x`` (12),
    control ``u`` (6), terminal pose (6, on the last node), jerk (scalar, per sample)."""

    y: np.ndarray
    x: np.ndarray
    u: np.ndarray
    terminal: np.ndarray
    jerk: float


class Condensing:
    """The horizon's linear maps at one grid position (computed once, reused).

    The horizon has ``N`` intervals: the first ``h0`` long (from now to the next grid point),
    the others ``h``. Stage-major stacking throughout: ``U = [u_0, ..., u_{N-1}]``.

    Parameters
    ----------
    h0, h : float
        First and other intervals [s].
    horizon : int
    weights : Weights
    perception : tuple, optional
        ``(A (6, 2, 2), B (6, 2), C (6, 2), D (6,))`` per axis (the otolith and canal models)
        for perceived-cue tracking; None tracks the physical cue.
    physical_share : float
        Perceived tracking: the share of the physical cue's error in the cost.
    bounds : Bounds, optional
        The constraints' numbers, for ``low`` and ``high``.
    middles : int, optional
        The intervals, from the first, whose middles are checked too (default: all ``N``).

    Attributes
    ----------
    Phi_n, G_n : (N, 12, 12), (N, 12, 6 N)
        Nodes 1..N: ``x_k = Phi_n[k-1] x0 + G_n[k-1] U``.
    Phi_m, G_m : (N, 12, 12), (N, 12, 6 N)
        The intervals' midpoints likewise.
    Phi_c, G_c : (P, 12, 12), (P, 12, 6 N)
        The ``P = N + middles`` points whose constraints are checked, all fixed in time (so
        that the last sample's plan was checked at every one of them but those its shift
        appends): the nodes 1..N, then the middles of the first ``middles`` intervals (the
        first one's, ``h / 2`` before node 1, even where it has passed: see ``checked``).
    checked : (P,) bool
        Which of those points are ahead (the first interval's middle is not once it is
        less than half an interval long).
    low, high : (R P + 2 R,)
        With ``bounds``: the bounds of the constraints at those points (infinite where a
        point is not checked) and of the terminal condition's braking points.
    tau : (N,)
        The midpoints' times ahead [s].
    M_z, M_e : (6 N or 12 N, 12), (6 N or 12 N, 6 N)
        The tracked errors ``P = M_z z0 + M_e E`` of the cue error ``E = Y - R``: ``E`` itself
        for physical tracking; for perceived tracking the perceived error (the error filter
        from its state ``z0``, axis-major (6, 2) flattened) stacked on ``E``.
    track_sqrt : (6 N or 12 N,)
        Square roots of the tracking weights (times the intervals' lengths; for perceived
        tracking, times ``1 - physical_share`` and ``physical_share``).
    Q, P_z : (6 N, 6 N), (6 N, 12)
        The tracking cost in the cue error: ``1/2 E'QE + z0' P_z' E`` (plus a constant).
    H_fixed, K_x, K_u : (6 N, 6 N), (6 N, 12), (6 N, 6)
        The cost's parts that do not depend on the linearisation: ``H = H_fixed + J^T J``,
        ``g = K_x x0 + K_u u_prev + ...``.
    """

    def __init__(self, h0: float, h: float, horizon: int, weights: Weights,
                 perception: tuple | None = None, physical_share: float = 1.0,
                 bounds: Bounds | None = None, middles: int | None = None) -> None:
        N = horizon
        n = NU * N
        steps = np.array([h0] + [h] * (N - 1))
        self.steps = steps
        self.tau = np.cumsum(steps) - 0.5 * steps
        Phi = np.eye(NX)
        G = np.zeros((NX, n))
        self.Phi_n = np.empty((N, NX, NX))
        self.G_n = np.empty((N, NX, n))
        self.Phi_m = np.empty((N, NX, NX))
        self.G_m = np.empty((N, NX, n))
        for k, hk in enumerate(steps):
            Am, Bm = _double_integrator(0.5 * hk)
            A, B = _double_integrator(hk)
            columns = slice(NU * k, NU * (k + 1))
            self.Phi_m[k] = Am @ Phi
            self.G_m[k] = Am @ G
            self.G_m[k][:, columns] += Bm
            Phi = A @ Phi
            G = A @ G
            G[:, columns] += B
            self.Phi_n[k] = Phi
            self.G_n[k] = G
        # The points whose constraints are checked: the nodes, and the middles of the first
        # ``middles`` intervals, where the plan is executed (further out, a plan is planned
        # again before it is executed, and its middles are checked once they come near; a
        # check at every middle costs 70 % more QP rows). All fixed in time, so that a plan
        # that kept them at one sample keeps them at the next. (Not the next sample's state:
        # a point a sample or two ahead that the last plan did not look at is all but fixed
        # by the current state, and a constraint there asks for any acceleration to move it
        # by a fraction of a millimetre.) Between two of them, half an interval apart, a
        # leg's length may pass its bound by at most its acceleration times (h / 2)^2 / 8;
        # the backoff is kept for that.
        centres = (np.cumsum(steps) - 0.5 * h)[:N if middles is None else middles]
        self.checked = np.concatenate([np.ones(N, bool), centres > 1e-9])
        extra = [self._state_at(max(t, 0.0), steps) for t in centres]
        self.Phi_c = np.concatenate([self.Phi_n, np.reshape([e[0] for e in extra], (-1, NX, NX))])
        self.G_c = np.concatenate([self.G_n, np.reshape([e[1] for e in extra], (-1, NX, n))])
        if bounds is not None:
            node_low, node_high = bounds.node()
            rows = np.concatenate([np.repeat(self.checked, NODE_ROWS),
                                   np.ones(TERMINAL_ROWS, bool)])
            points = self.checked.size + len(BRAKING_POINTS)
            self.low = np.where(rows, np.tile(node_low, points), -np.inf)
            self.high = np.where(rows, np.tile(node_high, points), np.inf)
        self.Phi_c2, self.G_c2 = self.Phi_c.reshape(-1, NX), self.G_c.reshape(-1, n)
        self.Phi_n2, self.G_n2 = self.Phi_n.reshape(N * NX, NX), self.G_n.reshape(N * NX, n)
        self.Phi_m2, self.G_m2 = self.Phi_m.reshape(N * NX, NX), self.G_m.reshape(N * NX, n)
        track_sqrt = np.sqrt(np.repeat(steps, NY) * np.tile(weights.y, N))
        if perception is None:
            self.M_z, self.M_e = np.zeros((NY * N, 2 * NY)), np.eye(NY * N)
            self.track_sqrt = track_sqrt
        else:
            M_z, M_e = self._error_maps(steps, perception)
            perceived, physical = math.sqrt(1.0 - physical_share), math.sqrt(physical_share)
            self.M_z = np.vstack([M_z, np.zeros_like(M_z)])
            self.M_e = np.vstack([M_e, np.eye(NY * N)])
            self.track_sqrt = np.concatenate([perceived * track_sqrt, physical * track_sqrt])
        # The Gauss-Newton terms of the tracking, ``H = J' Q J``, ``g = J' (P_z z0 + Q d)``.
        weighted = self.M_e * (self.track_sqrt ** 2)[:, None]
        self.Q = self.M_e.T @ weighted
        self.P_z = weighted.T @ self.M_z
        # state cost on nodes 1..N (node k weighted by the interval before it), terminal pose
        node_weights = np.outer(steps, weights.x)
        node_weights[-1, :6] += weights.terminal
        wn = node_weights.reshape(N, NX, 1)
        self.H_fixed = np.einsum("kil,kij->lj", self.G_n * wn, self.G_n)
        self.K_x = np.einsum("kil,kij->lj", self.G_n * wn, self.Phi_n)
        self.H_fixed[np.diag_indices(n)] += np.repeat(steps, NU) * np.tile(weights.u, N)
        # The change of acceleration, wherever the command will step: from the last sample's
        # to u_0, and from each interval's to the next (executed, a grid point is a sample
        # like any other). Without the second, a plan whose accelerations alternate from
        # interval to interval costs next to nothing (the cues at the midpoints do not see
        # it), and shifted by one interval at each grid point it flips the command's sign.
        steps_ = np.zeros((n - NU, n))
        steps_[:, NU:] += np.eye(n - NU)
        steps_[:, :-NU] -= np.eye(n - NU)
        self.H_fixed += weights.jerk * steps_.T @ steps_
        self.H_fixed[np.diag_indices(NU)] += weights.jerk
        self.K_u = np.zeros((n, NU))
        self.K_u[:NU] = -weights.jerk * np.eye(NU)

    @staticmethod
    def _state_at(t: float, steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(Phi, G)`` of the state at ``t`` [s] ahead (within the horizon)."""
        Phi, G = np.eye(NX), np.zeros((NX, NU * steps.size))
        for k, hk in enumerate(steps):
            span = min(hk, t)
            A, B = _double_integrator(span)
            Phi, G = A @ Phi, A @ G
            G[:, NU * k:NU * (k + 1)] += B
            t -= span
            if t <= 0.0:
                break
        return Phi, G

    @staticmethod
    def _error_maps(steps: np.ndarray, perception: tuple):
        N = steps.size
        n = NY * N
        A, B, C, D = perception
        M_z = np.zeros((n, 2 * NY))
        M_e = np.zeros((n, n))
        for a in range(NY):
            holds = {hk: first_order_hold(A[a], B[a][:, None], hk) for hk in set(steps)}
            Fz = np.eye(2)                      # z_k = Fz z0 + Fe E_a
            Fe = np.zeros((2, N))
            for k, hk in enumerate(steps):
                Phi, Gamma0, _ = holds[hk]
                Fz_next = Phi @ Fz
                Fe_next = Phi @ Fe
                Fe_next[:, k] += Gamma0[:, 0]
                row = NY * k + a
                M_z[row, 2 * a:2 * a + 2] = 0.5 * C[a] @ (Fz + Fz_next)
                M_e[row, a::NY] = 0.5 * C[a] @ (Fe + Fe_next)
                M_e[row, row] += D[a]
                Fz, Fe = Fz_next, Fe_next
        return M_z, M_e
