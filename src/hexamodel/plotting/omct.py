"""Bode plots of an OMCT (:func:`hexamodel.cueing.omct.run_omct`): gain and phase per test run
(a test left out draws no panel), fidelity regions where known, limited points marked.

The phase is drawn as the result, the table and the files give it, wrapped to (−180°, 180°]
(the line is broken where it wraps, not drawn across the plot); the figure's legend says so.
The key sits above the plots, so it covers no point, and each gain axis is scaled to hold all
of its points with a margin, over half a decade at least (so its tick labels are a legible
few). The ω axis spans the OMCT's twelve frequencies whatever was run
(one frequency run is a point on that axis, not the middle of a range of its own).
"""

from __future__ import annotations

import numpy as np

from hexamodel.cueing.omct.definition import FREQUENCIES
from hexamodel.plotting.base import new_figure

_LABELS = {"phi": "φ", "theta": "θ", "psi": "ψ", "f_x": "f_x", "f_y": "f_y", "f_z": "f_z"}
_UNITS = {"rad": "rad", "m/s2": "m/s²"}
#: The phase convention, as the legend states it.
PHASE_CONVENTION = "phase wrapped to (−180°, 180°], as in the table"
#: Margin around a gain axis's points, in decades (at least), so no marker sits on the edge.
GAIN_MARGIN_DECADES = 0.12
#: The least span of a gain axis, in decades: over less than 0.4 matplotlib labels every
#: minor tick, and between 11 and 18 (one frequency run, test 7's 14.3) those labels touched.
GAIN_MIN_DECADES = 0.5
#: Margin of the ω axis beyond the first and the last OMCT frequency, in decades (half the
#: step between two of them).
OMEGA_MARGIN_DECADES = 0.1


def gain_unit(test) -> str:
    """The unit of a test's gain, output over input: ``"1"`` when they agree, else e.g.
    ``"(m/s²)/rad"`` or ``"rad/(m/s²)"`` (a compound unit in parentheses)."""
    out, inp = _UNITS[test.output_unit], _UNITS[test.input_unit]
    if out == inp:
        return "1"

    def wrap(unit: str) -> str:
        return f"({unit})" if "/" in unit else unit

    return f"{wrap(out)}/{wrap(inp)}"


def panel_title(test) -> str:
    """``"test 1: θ → θ"``."""
    return f"test {test.number}: {_LABELS[test.input]} → {_LABELS[test.output]}"


def wrapped_phase_line(phase_deg: np.ndarray) -> np.ndarray:
    """``phase_deg`` (in (−180, 180]) with a NaN put between two neighbours more than 180°
    apart, where the phase wrapped: a line through it breaks there instead of crossing the
    plot. Shape (n,) to (n + wraps,)."""
    return _insert_breaks(phase_deg, phase_deg)


def _insert_breaks(values: np.ndarray, phase_deg: np.ndarray) -> np.ndarray:
    """``values`` with NaN at the places :func:`wrapped_phase_line` breaks ``phase_deg``."""
    wraps = np.flatnonzero(~unwrapped_steps(phase_deg)[:-1]) + 1
    return np.insert(np.asarray(values, dtype=float), wraps, np.nan)


def unwrapped_steps(phase_deg: np.ndarray) -> np.ndarray:
    """Per point of ``phase_deg``, whether the line goes on to the next one: False where the
    phase wraps (neighbours more than 180° apart) and at the last point. Shape (n,)."""
    phase = np.asarray(phase_deg, dtype=float)
    return np.append(np.abs(np.diff(phase)) <= 180.0, False)


def gain_limits(values: np.ndarray) -> tuple[float, float]:
    """Log-axis limits holding every positive finite value of ``values`` with a margin of
    at least :data:`GAIN_MARGIN_DECADES`, over at least :data:`GAIN_MIN_DECADES` (centred on
    the values; one decade around 1 when there is none)."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values) & (values > 0)]
    if not values.size:
        return 0.1, 10.0
    low, high = np.log10(values.min()), np.log10(values.max())
    margin = max(GAIN_MARGIN_DECADES, 0.08 * (high - low), (GAIN_MIN_DECADES - (high - low)) / 2)
    return 10.0 ** (low - margin), 10.0 ** (high + margin)


def omega_limits() -> tuple[float, float]:
    """The ω axis's limits [rad/s]: the OMCT's frequencies (:data:`FREQUENCIES`, all twelve,
    whichever were run) with a margin of :data:`OMEGA_MARGIN_DECADES`."""
    margin = 10.0 ** OMEGA_MARGIN_DECADES
    return FREQUENCIES[0] / margin, FREQUENCIES[-1] * margin


#: Inches of a row of tests (gain and phase), and of the margins above (title and key) and
#: below the rows: all ten tests are a 14 x 19 in figure.
ROW_INCHES, TOP_INCHES, BOTTOM_INCHES = 3.515, 0.855, 0.57


def tests_run(results) -> list[int]:
    """Indices of the tests any of ``results`` ran at some frequency (every test where none
    ran any): the tests a figure draws, a test left out (``--tests``) drawing no panel."""
    ran = [i for i in range(len(results[0].tests))
           if any(np.isfinite(result.gain[i]).any() for result in results)]
    return ran or list(range(len(results[0].tests)))


def _layout(count: int):
    """A figure for ``count`` tests in two columns (one for one test), five rows for ten:
    the figure, its rows and its columns."""
    columns = 1 if count == 1 else 2
    rows = -(-count // columns)
    height = TOP_INCHES + BOTTOM_INCHES + ROW_INCHES * rows
    figure = new_figure(figsize=(14 if columns == 2 else 8, height))
    return figure, rows, columns


def _axes(figure, count: int, rows: int, columns: int):
    """``count`` pairs (gain axis, phase axis), ``rows`` rows of ``columns`` columns of tests,
    column by column."""
    grid = figure.add_gridspec(2 * rows, columns, hspace=0.45, wspace=0.18)
    pairs = []
    for i in range(count):
        row, column = (i % rows) * 2, i // rows
        gain_axis = figure.add_subplot(grid[row, column])
        phase_axis = figure.add_subplot(grid[row + 1, column], sharex=gain_axis)
        pairs.append((gain_axis, phase_axis))
    return pairs


def _last_row(i: int, count: int, rows: int) -> bool:
    """Whether the ``i``-th of ``count`` panels is the last of its column."""
    return i % rows == rows - 1 or i == count - 1


def _frame(figure, title: str) -> None:
    """The title, the room for the key above the rows and the margins (the same inches for
    any size: those of the ten tests' figure)."""
    width, height = figure.get_size_inches()
    figure.suptitle(title, y=1.0 - 0.057 / height)
    figure.subplots_adjust(top=1.0 - TOP_INCHES / height, bottom=BOTTOM_INCHES / height,
                           left=0.98 / width, right=1.0 - 0.28 / width)


def _draw(gain_axis, phase_axis, omega, gain, phase, limited, colour: str, mark: str):
    """One result's points of one test, limited points as crosses of the colour ``mark``;
    returns the line (for the key)."""
    (line,) = gain_axis.loglog(omega, gain, "o-", color=colour, ms=4, lw=1.2)
    phase_axis.semilogx(_insert_breaks(omega, phase), wrapped_phase_line(phase), "o-",
                        color=colour, ms=4, lw=1.2)
    if limited.any():
        for axis, values in ((gain_axis, gain), (phase_axis, phase)):
            axis.plot(omega[limited], values[limited], "x", color=mark, ms=8, mew=2,
                      zorder=3)
    return line


def _finish(gain_axis, phase_axis, test, gains, last_row: bool) -> None:
    gain_axis.set_ylim(*gain_limits(gains))
    gain_axis.set_xlim(*omega_limits())  # (the phase axis shares it)
    gain_axis.set_ylabel(f"gain [{gain_unit(test)}]", fontsize=8)
    phase_axis.set_ylim(-195, 195)
    phase_axis.set_yticks([-180, -90, 0, 90, 180])
    phase_axis.set_ylabel("phase [°]", fontsize=8)
    gain_axis.set_title(panel_title(test), fontsize=10)
    for axis in (gain_axis, phase_axis):
        axis.tick_params(labelsize=8)
        axis.grid(alpha=0.3, which="both")
    if last_row:
        phase_axis.set_xlabel("ω [rad/s]")


def _key(figure, handles, labels) -> None:
    """The key above the plots, in one row (it covers none of them)."""
    figure.legend(handles, labels, loc="upper center", ncol=len(handles), fontsize=9,
                  bbox_to_anchor=(0.5, 1.0 - 0.323 / figure.get_figheight()), frameon=False)


def _limited_handle(axis, colour: str = "red"):
    (handle,) = axis.plot([], [], "x", color=colour, ms=8, mew=2)
    return handle


def omct_figure(result, regions=None, title: str = ""):
    """A matplotlib Figure: for each test run (all ten, or those of ``--tests``), gain
    (log-log) and phase.

    Parameters
    ----------
    result : OmctResult
    regions : OmctRegions, optional
        Drawn as shaded bands where both bounds of a point are given, as lines where one is.
    title : str
    """
    shown = tests_run([result])
    figure, rows, columns = _layout(len(shown))
    w = result.frequencies
    handles, labels = [], []
    for n, (i, (gain_axis, phase_axis)) in enumerate(
            zip(shown, _axes(figure, len(shown), rows, columns), strict=True)):
        test = result.tests[i]
        ran = np.isfinite(result.gain[i]) & np.isfinite(result.phase_deg[i])
        gain, phase, limited = result.gain[i][ran], result.phase_deg[i][ran], \
            result.limited[i][ran]
        line = _draw(gain_axis, phase_axis, w[ran], gain, phase, limited, "tab:blue",
                     "red")
        if not handles:
            handles, labels = [line], [f"gain, {PHASE_CONVENTION}"]
        if limited.any() and len(handles) == 1:
            handles.append(_limited_handle(gain_axis))
            labels.append("a limit acted")
        drawn = [gain]
        if regions is not None:
            for axis, low, high in ((gain_axis, regions.gain_min[i], regions.gain_max[i]),
                                    (phase_axis, regions.phase_min_deg[i],
                                     regions.phase_max_deg[i])):
                both = np.isfinite(low) & np.isfinite(high)
                if both.any():
                    band = axis.fill_between(w, np.where(both, low, np.nan),
                                             np.where(both, high, np.nan), color="tab:green",
                                             alpha=0.2)
                    if "fidelity region" not in labels:
                        handles.append(band)
                        labels.append("fidelity region")
                for bound in (low, high):
                    if np.isfinite(bound).any():
                        axis.plot(w, bound, "--", color="tab:green", lw=1)
                        if axis is gain_axis:
                            drawn.append(bound)
        _finish(gain_axis, phase_axis, test, np.concatenate(drawn),
                last_row=_last_row(n, len(shown), rows))
    _frame(figure, title or f"OMCT, {result.chain} chain")
    _key(figure, handles, labels)
    return figure


def omct_comparison_figure(results: dict, title: str = ""):
    """A matplotlib Figure overlaying several OMCTs (e.g. two cueing algorithms on one
    platform): for each test run (by any of them), gain (log-log) and phase, one colour per
    result, limited points marked with a cross of its colour; frequencies a result did not
    run are left out.

    Parameters
    ----------
    results : dict of str to OmctResult
        Label to result, drawn in this order.
    title : str
    """
    colours = ("tab:blue", "tab:orange", "tab:green", "tab:purple")
    first = next(iter(results.values()))
    shown = tests_run(list(results.values()))
    figure, rows, columns = _layout(len(shown))
    handles, labels = {}, {}
    for n_test, (i, (gain_axis, phase_axis)) in enumerate(
            zip(shown, _axes(figure, len(shown), rows, columns), strict=True)):
        test = first.tests[i]
        gains = []
        for n, (label, result) in enumerate(results.items()):
            colour = colours[n % len(colours)]
            ran = np.isfinite(result.gain[i]) & np.isfinite(result.phase_deg[i])
            gain, phase = result.gain[i][ran], result.phase_deg[i][ran]
            limited = result.limited[i][ran]
            gains.append(gain)
            line = _draw(gain_axis, phase_axis, result.frequencies[ran], gain, phase, limited,
                         colour, colour)
            handles.setdefault(label, line)
            labels.setdefault(label, label)
            if limited.any():
                handles.setdefault(f"{label}!", _limited_handle(gain_axis, colour))
                labels.setdefault(f"{label}!", f"{label}: a limit acted")
        _finish(gain_axis, phase_axis, test, np.concatenate(gains),
                last_row=_last_row(n_test, len(shown), rows))
    _frame(figure, (title or "OMCT") + f"; {PHASE_CONVENTION}")
    order = [key for label in results for key in (label, f"{label}!") if key in handles]
    _key(figure, [handles[k] for k in order], [labels[k] for k in order])
    return figure
