"""The batched platform chain: every frequency's runs cut into pieces, the pieces side by side
in lanes of one batch per worker on a common grid, brought back to each frequency's own
samples by cubic Hermite interpolation (the comment below says why and how well)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hexamodel._compiled import batch as _batch
from hexamodel.cueing.omct.commanded import PAST, PAST_BATCHED, commands_at
from hexamodel.cueing.omct.definition import FREQUENCIES
from hexamodel.cueing.omct.response import OmctPoint, measured_points
from hexamodel.cueing.omct.servo_chain import cues_and_limits, derivative

if TYPE_CHECKING:
    from hexamodel.cueing.omct.definition import OmctOptions, OmctTest
    from hexamodel.model.platform import Platform
    from hexamodel.model.washout_parameters import WashoutParameters

# --- the batched platform chain ----------------------------------------------------------
#
# Integrated one frequency at a time (above), the platform chain is ~20 000 RK4 steps of a
# batch of ten, and a step's cost is numpy's per-call overhead more than the batch's size
# (CPU per step on this machine: 3.4 ms for 10 runs, 3.5 for 20, 4.9 for 60, 6.6 for 120).
# So the runs go side by side into one batch per worker, at one step:
#
# - pieces: a run longer than ``PIECE_TIME`` is cut into pieces, each simulated from the
#   commanded state ``lead_time`` before its first sample, as the run itself is (the
#   servo's transient from there has died out by many orders of magnitude when the piece's
#   samples begin; the plant is stateless but for (q, q'));
# - lanes: each piece takes one slot per test, and pieces follow one another in the same
#   slots (first-fit decreasing into "lanes" as long as the longest piece), each frequency
#   in one worker's batch: all twelve make thirteen lanes of at most 1 707 steps, six or
#   seven per worker;
# - the common grid ``h = options.dt`` (each frequency's own step is at most that, shortened
#   by up to 1 % so that a period is a whole number of samples): each piece's servo follows
#   the same reference as before, its commanded samples interpolated linearly (now at the
#   common grid's RK4 stages), and its state is brought back to the frequency's own samples
#   by cubic Hermite interpolation: pose from (q, q'), rate from (q', q''), acceleration
#   from (q'', q'''), those derivatives by central differences on the common grid. The
#   interpolation error is O((w h)^4), about 1e-6 of the signal at 16 rad/s, and the
#   single-bin DFT over whole periods sees the same samples as before.
#
# The result differs from the per-frequency integration (:func:`run_frequency`) by RK4's
# error at a step up to 1 % longer (the reference's kinks at the own samples now fall inside
# RK4 steps), the interpolation and the pieces' start: tests/test_omct.py bounds it.

#: Longest stretch of a run's own samples one piece covers [s] (plus ``lead_time``).
PIECE_TIME = 16.0


@dataclass(frozen=True)
class Piece:
    """Own samples ``lo`` to ``hi`` (exclusive) of frequency ``k``'s run, simulated from
    sample ``begin`` (``lead_time`` earlier, or the run's first) for ``nodes`` common-grid
    nodes: to the last sample, plus six so that the differences and the interpolation there
    are central ones."""

    k: int
    begin: int
    lo: int
    hi: int
    nodes: int


def pieces_of(options: OmctOptions, k: int, piece_time: float = PIECE_TIME) -> list[Piece]:
    """Frequency ``k``'s run (own samples from the simulation's start to ``end + 2``) in
    pieces of at most ``piece_time`` [s] of samples."""
    step, _, start, end = options.timing(FREQUENCIES[k])
    lead = int(np.ceil(options.lead_time / step - 1e-9))
    first = max(0, start - lead)
    longest = max(1, int(piece_time / step))
    pieces = []
    for lo in range(first, end + PAST, longest):
        hi = min(lo + longest, end + PAST)
        begin = first if lo == first else lo - lead
        span = (hi - 1 - begin) * step
        pieces.append(Piece(k, begin, lo, hi, int(np.ceil(span / options.dt - 1e-9)) + 7))
    return pieces


def packs_of(options: OmctOptions, ks, workers: int,
           piece_time: float = PIECE_TIME) -> list[list[tuple[Piece, ...]]]:
    """The frequencies ``ks`` shared among at most ``workers`` batches (each frequency whole
    in one, so that the batch can finish its points; the longest runs first, each to the
    least loaded batch), and each batch's pieces in lanes (first-fit decreasing into lanes
    as long as the longest piece of all, longest lane first)."""
    pieces = {k: pieces_of(options, k, piece_time) for k in ks}
    capacity = max(p.nodes for group in pieces.values() for p in group)
    loads, groups = [0] * workers, [[] for _ in range(workers)]
    for k in sorted(ks, key=lambda k: -sum(p.nodes for p in pieces[k])):
        i = loads.index(min(loads))
        groups[i].append(k)
        loads[i] += sum(p.nodes for p in pieces[k])
    packs = []
    for group in groups:
        lanes: list[list[Piece]] = []
        for piece in sorted((p for k in group for p in pieces[k]), key=lambda p: -p.nodes):
            for lane in lanes:
                if lane_length(lane) + piece.nodes <= capacity:
                    lane.append(piece)
                    break
            else:
                lanes.append([piece])
        if lanes:
            packs.append(sorted((tuple(lane) for lane in lanes), key=lane_length,
                                reverse=True))
    return packs


def lane_length(lane) -> int:
    return sum(p.nodes for p in lane)


def _hermite(values: np.ndarray, slopes: np.ndarray, step: float,
             time: np.ndarray) -> np.ndarray:
    """Cubic Hermite interpolation of samples (T, ...) at ``n step`` with their time
    derivatives ``slopes``, at ``time`` (S,) within the samples' span."""
    x = np.clip(time / step, 0.0, values.shape[0] - 1.0)
    n = np.minimum(x.astype(int), values.shape[0] - 2)
    u = (x - n).reshape((-1,) + (1,) * (values.ndim - 1))
    u2, u3 = u * u, u * u * u
    return ((2.0 * u3 - 3.0 * u2 + 1.0) * values[n] + (u3 - 2.0 * u2 + u) * step * slopes[n]
            + (3.0 * u2 - 2.0 * u3) * values[n + 1] + (u3 - u2) * step * slopes[n + 1])


def run_lanes(platform: Platform, parameters: WashoutParameters, options: OmctOptions,
               lanes: tuple[tuple[Piece, ...], ...], tests: tuple[OmctTest, ...],
               amplitudes: dict[int, tuple[float, ...]],
               report: Callable[[float], None] | None = None) -> dict[int, list[OmctPoint]]:
    """The platform chain of ``tests`` for the pieces in ``lanes`` (all pieces of each
    frequency among them) as one batch on the common grid (see the comment above);
    ``report(fraction)`` is called as it goes (an exception it raises stops the run).
    Returns the points per frequency index."""
    from hexamodel.dynamics.control import PDGravity
    from hexamodel.dynamics.forward import step as forward_step

    h = options.dt
    width = len(tests)
    neutral = platform.neutral_pose
    ks = sorted({p.k for lane in lanes for p in lane})
    commands = {k: commands_at(platform, parameters, options, k, tests, amplitudes[k],
                             past=PAST_BATCHED) for k in ks}
    # Where each piece sits: lane (its slots), first node; the longest lane is the batch's.
    place = []
    for lane_index, lane in enumerate(lanes):
        offset = 0
        for piece in lane:
            place.append((piece, slice(lane_index * width, (lane_index + 1) * width), offset,
                          piece is lane[-1]))
            offset += piece.nodes
    length = max(lane_length(lane) for lane in lanes)
    batch = len(lanes) * width

    # The servo's reference at every RK4 stage (node m/2 of the common grid, m = 0 .. 2L-2):
    # each piece's commanded samples from its ``begin`` interpolated linearly at its own
    # time, held after the last (a lane's last piece to the batch's end: it rests there).
    stages = 2 * length - 1
    reference_pose = np.empty((stages, batch, 6))
    reference_rate = np.empty((stages, batch, 6))
    starts = {}                                     # node -> [(slots, pose, rate)]
    for piece, slots, offset, last_in_lane in place:
        c = commands[piece.k]
        pose = neutral + np.stack([r.pose[piece.begin:] for r in c.results], axis=1)
        rate = np.stack([r.velocity[piece.begin:] for r in c.results], axis=1)
        m = np.arange(2 * offset, stages if last_in_lane else 2 * (offset + piece.nodes) - 1)
        x = np.clip((m - 2 * offset) * (0.5 * h) / c.step, 0.0, pose.shape[0] - 1.0)
        n = np.minimum(x.astype(int), pose.shape[0] - 2)
        w = (x - n)[:, None, None]
        reference_pose[m, slots] = (1.0 - w) * pose[n] + w * pose[n + 1]
        reference_rate[m, slots] = (1.0 - w) * rate[n] + w * rate[n + 1]
        starts.setdefault(offset, []).append((slots, pose[0], rate[0]))

    def reference(t):
        m = int(round(2.0 * t / h))
        return reference_pose[m], reference_rate[m], None

    servo = PDGravity(platform, reference, stiffness=options.servo_stiffness,
                      damping=options.servo_damping, legs=options.legs)
    gains = (options.servo_stiffness, options.servo_damping, options.legs)
    lib = _batch.library(options.compiled)
    if lib is not None:   # the reference's leg lengths and speeds at every stage, at once
        reference_lengths, reference_speeds = _batch.legs(
            lib, platform, reference_pose, reference_rate, speeds=True)
    q, qd = np.empty((batch, 6)), np.empty((batch, 6))
    poses, rates, taus = (np.empty((length, batch, 6)) for _ in range(3))
    every = max(1, length // 100)
    for n in range(length):
        # A piece starts at the state of its first command (as _platform_chain's run); the
        # step into this node (the previous piece's last, which read this piece's reference
        # at its end) is thrown away.
        for slots, pose, rate in starts.get(n, ()):
            q[slots], qd[slots] = pose, rate
        poses[n], rates[n] = q, qd
        if lib is not None and n + 1 < length:
            try:   # the servo's forces and one RK4 step of the whole batch in one C call
                _batch.servo_step(lib, platform, reference_lengths[2 * n:2 * n + 3],
                                  reference_speeds[2 * n:2 * n + 3], gains, options.legs,
                                  options.friction, h, 0, q, qd, taus[n])
            except _batch.Refused:   # an exactly singular matrix: numpy's step from here
                q[:], qd[:] = poses[n], rates[n]
                lib = None
            else:
                if report is not None and n % every == 0:
                    report(n / length)
                continue
        taus[n] = servo(n * h, q, qd)
        if n + 1 < length:
            q, qd = forward_step(platform, servo, n * h, q, qd, h, legs=options.legs,
                                 friction=options.friction, initial_forces=taus[n])
        if report is not None and n % every == 0:
            report(n / length)

    relative = {k: np.full((c.end + PAST, width, 6), np.nan) for k, c in commands.items()}
    forces = {k: np.full((c.end + PAST, width, 3), np.nan) for k, c in commands.items()}
    platform_limits: dict[int, list[set]] = {}
    for piece, slots, offset, _ in place:
        c = commands[piece.k]
        nodes = slice(offset, offset + piece.nodes)
        q, qd, tau = poses[nodes, slots], rates[nodes, slots], taus[nodes, slots]
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            raise ValueError("omct: the platform's simulation diverged (servo too stiff "
                             "for dt?)")
        qdd = derivative(qd, h)          # as in _platform_chain, on the common grid
        qddd = derivative(qdd, h)
        own = c.step * np.arange(piece.lo - piece.begin, piece.hi - piece.begin)
        # The limits over the piece's own samples (the actuator forces at the nodes there)
        sampled = slice(int(own[0] / h), int(np.ceil(own[-1] / h - 1e-9)) + 1)
        rows, forces_k, acted = cues_and_limits(
            platform, parameters, _hermite(q, qd, h, own), _hermite(qd, qdd, h, own),
            _hermite(qdd, qddd, h, own), tau[sampled])
        relative[piece.k][piece.lo:piece.hi] = rows
        forces[piece.k][piece.lo:piece.hi] = forces_k
        for i, names in enumerate(acted):
            platform_limits.setdefault(piece.k, [set() for _ in tests])[i].update(names)
    for k, acted in platform_limits.items():
        for i, names in enumerate(acted):
            commands[k].limits[i] += [name for name in ("force", "stroke") if name in names]
    if report is not None:
        report(1.0)
    return {k: measured_points(c, tests, relative[k], forces[k]) for k, c in commands.items()}
