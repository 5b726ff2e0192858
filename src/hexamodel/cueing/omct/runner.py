"""Running an OMCT: the batches (the platform chain's packs of lanes, or the commanded
chain's frequencies) through a mapper, and the result per test and frequency."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from hexamodel.cueing.omct.definition import FREQUENCIES, TESTS, OmctOptions, OmctTest
from hexamodel.cueing.omct.files import read_amplitudes
from hexamodel.cueing.omct.lanes import lane_length, packs_of, run_lanes
from hexamodel.cueing.omct.servo_chain import run_frequency
from hexamodel.model.washout_parameters import WashoutParameters

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


@dataclass(frozen=True)
class OmctResult:
    """An OMCT: per test (rows, :data:`TESTS` order) and frequency (columns).

    Attributes
    ----------
    frequencies : (12,)
        [rad/s].
    chain : str
    tests : tuple of OmctTest
    amplitude, gain, phase_deg, distortion : (10, 12)
        Input amplitude (rad or m/s²); gain (output over input, SI); phase [deg] in
        (-180, 180]; distortion [1].
    limits : tuple of tuples of tuples of str
        What acted per point (``"safety"``, ``"tilt_angle"``, ``"tilt_rate"``, ``"force"``,
        ``"stroke"``; for the MPC ``"fallback"``, a sample fell back to the classical
        washout, and ``"mpc_bound"``, one of its leg or tilt constraints was reached).
    algorithm : str
        The cueing algorithm driven (:data:`ALGORITHMS`).
    """

    frequencies: np.ndarray
    chain: str
    tests: tuple[OmctTest, ...]
    amplitude: np.ndarray
    gain: np.ndarray
    phase_deg: np.ndarray
    distortion: np.ndarray
    limits: tuple = field(repr=False)
    algorithm: str = "classical"

    @property
    def limited(self) -> np.ndarray:
        """(10, 12) bool: whether any limit acted."""
        return np.array([[bool(p) for p in row] for row in self.limits])

    def to_dict(self) -> dict:
        """The JSON object of ``hexamodel omct --json`` (plain Python types)."""
        def floats(row):
            return [float(v) if np.isfinite(v) else None for v in row]

        return {
            "frequencies": [float(w) for w in self.frequencies],
            "chain": self.chain,
            "algorithm": self.algorithm,
            "tests": [{
                "test": test.number, "input": test.input, "output": test.output,
                "input_unit": test.input_unit, "output_unit": test.output_unit,
                "amplitude": floats(self.amplitude[i]), "gain": floats(self.gain[i]),
                "phase_deg": floats(self.phase_deg[i]),
                "distortion": floats(self.distortion[i]),
                "limited": [bool(v) for v in self.limited[i]],
                "limits": [list(v) for v in self.limits[i]],
            } for i, test in enumerate(self.tests)],
        }


#: ``mapper(function, items, done)``: ``[function(item) for item in items]`` in order,
#: anywhere (e.g. one task per item on a Dask cluster:
#: :func:`hexamodel.analysis.cluster.client_mapper`), ``done()`` as each finishes.
Mapper = Callable[[Callable, Sequence, Callable[[], None] | None], list]


def serial_mapper(function: Callable, items: Sequence,
                  done: Callable[[], None] | None = None) -> list:
    """The :data:`Mapper` of this process: the items one after the other."""
    results = []
    for item in items:
        results.append(function(item))
        if done is not None:
            done()
    return results


def _pack_job(job: tuple) -> dict:
    """:func:`run_lanes` of one job tuple (what a mapper's worker runs)."""
    return run_lanes(*job, None)


def _frequency_job(job: tuple) -> list:
    """:func:`run_frequency` of one job tuple."""
    return run_frequency(*job)


def _run_packs(platform, parameters, options, packs, tests, amplitudes, progress, mapper):
    """:func:`run_lanes` of each pack of lanes: in this process without a ``mapper``,
    reporting as the batches advance; else through ``mapper``, reporting as packs finish.
    Returns the packs' points."""
    weights = np.array([max(lane_length(lane) for lane in pack) for pack in packs],
                       dtype=float)
    weights /= weights.sum()
    if mapper is None:
        points = []
        for i, pack in enumerate(packs):
            before = float(weights[:i].sum())
            report = None if progress is None else (
                lambda fraction, before=before, share=weights[i]:
                progress(before + share * fraction))
            points.append(run_lanes(platform, parameters, options, pack, tests, amplitudes,
                                     report))
        if progress is not None:
            progress(1.0)
        return points
    finished = []

    def done():
        finished.append(1)
        if progress is not None:   # packs finish in any order: the share of the work done
            progress(float(np.sort(weights)[:len(finished)].sum()))

    jobs = [(platform, parameters, options, pack, tests, amplitudes) for pack in packs]
    return mapper(_pack_job, jobs, done)


def run_omct(platform: Platform, parameters: WashoutParameters | None = None,
             amplitudes: np.ndarray | None = None, options: OmctOptions | None = None, *,
             workers: int = 2, progress: Callable[[float], None] | None = None,
             tests: tuple[int, ...] | None = None,
             frequencies: tuple[int, ...] | None = None,
             mapper: Mapper | None = None) -> OmctResult:
    """Run an OMCT: every test at every frequency.

    Parameters
    ----------
    platform : Platform
    parameters : WashoutParameters, optional
    amplitudes : array_like, shape (10, 12), optional
        Input amplitudes [rad or m/s²] per test (:data:`TESTS` order) and frequency; default
        :func:`read_amplitudes` of the shipped table.
    options : OmctOptions, optional
    workers : int
        Batches the ``platform`` chain's runs are shared among (one per worker of the
        ``mapper``; at most one per lane, four for all twelve frequencies); 1: one batch.
    progress : callable, optional
        Called with the fraction done (0 to 1) as frequencies finish (``platform`` chain in
        one batch in this process: as it advances, about every 1 % of its steps; in several:
        as each finishes); an exception it raises stops the run and propagates.
    tests : tuple of int, optional
        Test numbers to run (default all); rows of the others are NaN.
    frequencies : tuple of int, optional
        Indices k of :data:`FREQUENCIES` to run (default all); columns of the others are NaN.
    mapper : callable, optional
        Where the batches (``commanded`` chain: the frequencies) run: a :data:`Mapper`, e.g.
        :func:`hexamodel.analysis.cluster.client_mapper` of a Dask client (what
        ``hexamodel omct`` does); default this process, one after the other.

    Returns
    -------
    OmctResult
    """
    parameters = WashoutParameters() if parameters is None else parameters
    options = OmctOptions() if options is None else options
    amplitudes = read_amplitudes() if amplitudes is None else np.asarray(amplitudes, float)
    if amplitudes.shape != (len(TESTS), len(FREQUENCIES)):
        raise ValueError(f"amplitudes must have shape (10, 12), got {amplitudes.shape}")
    if not np.all(np.isfinite(amplitudes) & (amplitudes > 0)):
        raise ValueError("amplitudes must be positive and finite")
    workers = int(workers)
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    chosen = tuple(t for t in TESTS if tests is None or t.number in tests)
    if not chosen:
        raise ValueError(f"tests: no such test among {tests}")
    rows = [TESTS.index(t) for t in chosen]
    # Longest runs first, so that the pool's workers finish together.
    chosen_k = range(len(FREQUENCIES)) if frequencies is None else sorted(set(frequencies))
    if not chosen_k or not all(0 <= k < len(FREQUENCIES) for k in chosen_k):
        raise ValueError(f"frequencies must be indices 0 to 11, got {frequencies}")
    order = sorted(chosen_k, key=lambda k: -options.timing(FREQUENCIES[k])[3])
    weight = {k: options.timing(FREQUENCIES[k])[3] for k in order}
    total = float(sum(weight.values()))
    shape = (len(TESTS), len(FREQUENCIES))
    gain, phase, distortion = (np.full(shape, np.nan) for _ in range(3))
    limits = [[() for _ in FREQUENCIES] for _ in TESTS]

    def store(k, points):
        for row, point in zip(rows, points, strict=True):
            gain[row, k], phase[row, k] = point.gain, point.phase_deg
            distortion[row, k], limits[row][k] = point.distortion, point.limits

    if progress is not None:
        progress(0.0)
    if options.chain == "platform":
        # One batch per worker (run_lanes): the frequencies shared out among the workers,
        # their runs in pieces, the pieces in lanes.
        packs = packs_of(options, order, workers)
        job_amplitudes = {k: tuple(float(amplitudes[r, k]) for r in rows) for k in order}
        for points in _run_packs(platform, parameters, options, packs, chosen,
                                 job_amplitudes, progress, mapper):
            for k, p in points.items():
                store(k, p)
        return OmctResult(np.array(FREQUENCIES), options.chain, TESTS, amplitudes.copy(),
                          gain, phase, distortion, tuple(tuple(row) for row in limits),
                          options.algorithm)
    jobs = [(platform, parameters, options, k, chosen,
             tuple(float(amplitudes[r, k]) for r in rows)) for k in order]
    finished = []

    def done():   # frequencies finish in any order: the share of the work done, at least
        finished.append(1)
        if progress is not None:   # may raise to cancel (the GUI's Worker)
            progress(float(sum(sorted(weight.values())[:len(finished)])) / total)

    for k, points in zip(order, (mapper or serial_mapper)(_frequency_job, jobs, done),
                         strict=True):
        store(k, points)
    return OmctResult(np.array(FREQUENCIES), options.chain, TESTS, amplitudes.copy(), gain,
                      phase, distortion, tuple(tuple(row) for row in limits), options.algorithm)
