"""The MPC's soft tilt-rate limit: slack variables that make a QP cost the cue's roll and
pitch rates beyond the span the aircraft's rotation allows.

The classical washout rate-limits its tilt, because a cab tilted faster than the pilot's
rotation threshold is felt to rotate. The MPC has no tilt channel of its own (gravity comes
in through the cab's attitude), so the limit is put on what the pilot feels: at each stage
``k`` of the horizon and for roll and pitch, the cue's rate ``c_k`` may move freely between
zero and the aircraft's rate ``a_k`` (a rotation the aircraft has, cued in part), and by at
most ``L`` beyond that span,

    min(0, a_k) - L - s_k  <=  c_k  <=  max(0, a_k) + L + s_k,    s_k >= 0,

each slack costing ``1/2 w h_k s_k^2`` (``h_k`` the stage's length). At the QP's optimum
``s_k`` is the excess itself, so the QP minimises its own cost plus
``1/2 sum w h_k excess_k^2``: a convex, exact soft limit (no guess of which stages exceed it),
near a hard one for a large ``w``, and never infeasible (the slack takes what the state's
inertia cannot avoid).

Numbers only: the controller (:mod:`hexamodel.cueing.mpc`) linearises ``c_k`` about its plan
and calls :func:`with_tilt_rate_slacks`.
"""

from __future__ import annotations

import numpy as np

#: A slack's upper bound and a row's open side: none (every solver offered takes infinite
#: bounds; a large finite one made PIQP's interior point fail).
OPEN = np.inf


def rate_span(flown: np.ndarray, limit: float) -> tuple[np.ndarray, np.ndarray]:
    """``(low, high)``: the cue rates allowed without cost, ``min(0, a) - L`` to
    ``max(0, a) + L``, elementwise for the aircraft's rates ``flown`` [rad/s]."""
    flown = np.asarray(flown, dtype=float)
    return np.minimum(flown, 0.0) - limit, np.maximum(flown, 0.0) + limit


def excess(cue: np.ndarray, flown: np.ndarray, limit: float) -> np.ndarray:
    """How far the cue's rates ``cue`` lie outside :func:`rate_span` [rad/s], >= 0."""
    low, high = rate_span(flown, limit)
    cue = np.asarray(cue, dtype=float)
    return np.maximum(0.0, np.maximum(cue - high, low - cue))


def with_tilt_rate_slacks(H: np.ndarray, g: np.ndarray, A: np.ndarray, lba: np.ndarray,
                          uba: np.ndarray, lbx: np.ndarray, ubx: np.ndarray,
                          cue: np.ndarray, jacobian: np.ndarray, plan: np.ndarray,
                          flown: np.ndarray, limit: float, weights: np.ndarray):
    """The QP ``min 1/2 x'Hx + g'x, lba <= A x <= uba, lbx <= x <= ubx`` over ``x = U``
    extended to ``x = [U, s]`` with one slack per limited rate (module docstring).

    Parameters
    ----------
    H, g, A, lba, uba, lbx, ubx
        The QP in ``U`` (n variables, m rows).
    cue : (r,)
        The limited cue rates [rad/s] at the linearisation point ``plan``.
    jacobian : (r, n)
        Their derivative with respect to ``U``: ``c(U) = cue + jacobian (U - plan)``.
    plan : (n,)
    flown : (r,)
        The aircraft's rates [rad/s] at the same stages and axes.
    limit : float
        ``L`` [rad/s].
    weights : (r,)
        ``w h_k`` of each slack.

    Returns
    -------
    H, g, A, lba, uba, lbx, ubx
        The extended QP: ``n + r`` variables, ``m + 2 r`` rows (``c - s <= high``, then
        ``c + s >= low``).
    """
    r, n = jacobian.shape
    low, high = rate_span(flown, limit)
    offset = cue - jacobian @ plan            # c(U) = offset + jacobian U
    H2 = np.zeros((n + r, n + r))
    H2[:n, :n] = H
    H2[n:, n:] = np.diag(weights)
    rows = np.zeros((2 * r, n + r))
    rows[:r, :n] = jacobian
    rows[:r, n:] = -np.eye(r)
    rows[r:, :n] = jacobian
    rows[r:, n:] = np.eye(r)
    A2 = np.vstack([np.hstack([A, np.zeros((A.shape[0], r))]), rows])
    inf = np.full(r, OPEN)
    lba2 = np.concatenate([lba, -inf, low - offset])
    uba2 = np.concatenate([uba, high - offset, inf])
    return (H2, np.concatenate([g, np.zeros(r)]), A2, lba2, uba2,
            np.concatenate([lbx, np.zeros(r)]), np.concatenate([ubx, np.full(r, OPEN)]))


def slacks_for(cue: np.ndarray, flown: np.ndarray, limit: float) -> np.ndarray:
    """The slacks that make the rows of :func:`with_tilt_rate_slacks` hold at the
    linearisation point itself (a feasible start): the excess there."""
    return excess(cue, flown, limit)
