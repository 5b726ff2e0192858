"""One figure for a cueing run: what the flight model did, what the pilot felt, what the legs did.

Used by ``hexamodel cue`` and the examples in ``examples/cosim``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hexamodel.plotting.base import LEG_COLOURS, new_figure


def plot_cueing(path, time, aircraft_force, aircraft_rate, cue_force, cue_rate, leg_force,
                leg_length, limited, platform, title="", perceived=None) -> Path:
    """Write :func:`cueing_figure` of these arguments to the PNG ``path``; returns it."""
    figure = cueing_figure(time, aircraft_force, aircraft_rate, cue_force, cue_rate, leg_force,
                           leg_length, limited, platform, title, perceived)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=90)
    return path


def cueing_figure(time, aircraft_force, aircraft_rate, cue_force, cue_rate, leg_force,
                  leg_length, limited, platform, title="", perceived=None):
    """A matplotlib Figure: specific force and body rates (flight model vs cue), leg forces
    and lengths against their limits, and where the safety layer acted. Each panel's key
    sits in a row just above it, outside every panel's data (it covers no curve); the title
    (``title``) above them all.

    Parameters
    ----------
    time : (T,)
        [s].
    aircraft_force, cue_force : (T, 3)
        Specific force at the pilot, aircraft body axes [m/s²].
    aircraft_rate, cue_rate : (T, 3)
        Body rates [rad/s].
    leg_force, leg_length : (T, 6)
        [N], [m].
    limited : (T,) bool
    platform : hexamodel.Platform
        For the limit lines and gravity.
    perceived : (Perceived, Perceived), optional
        What the pilot perceives of the flight model's motion and of the cues
        (:func:`hexamodel.cueing.perception.perceive`): drawn in two more panels.
    """
    actuator = platform.actuator
    colours = ("tab:blue", "tab:orange", "tab:green")
    rows = 4 if perceived is None else 6
    figure = new_figure(figsize=(11, 12 if perceived is None else 17), layout="constrained")
    axes = figure.subplots(rows, 1, sharex=True)
    rest = np.array([0.0, 0.0, -platform.gravity])
    for i, axis in enumerate("xyz"):
        axes[0].plot(time, aircraft_force[:, i] - rest[i], "--", color=colours[i], lw=1,
                     label=f"flight model f_{axis}" + (" + g" if axis == "z" else ""))
        axes[0].plot(time, cue_force[:, i] - rest[i], color=colours[i], lw=1.4,
                     label=f"cue f_{axis}" + (" + g" if axis == "z" else ""))
    axes[0].set_ylabel("specific force at the pilot\n[m/s²], body axes")
    for i, axis in enumerate("pqr"):
        axes[1].plot(time, np.degrees(aircraft_rate[:, i]), "--", color=colours[i], lw=1,
                     label=f"flight model {axis}")
        axes[1].plot(time, np.degrees(cue_rate[:, i]), color=colours[i], lw=1.4,
                     label=f"cue {axis}")
    axes[1].set_ylabel("body rate [°/s]")
    for leg in range(6):
        axes[2].plot(time, leg_force[:, leg] / 1e3, lw=1, color=LEG_COLOURS[leg],
                     label=f"leg {leg + 1}")
    axes[2].set_ylabel("leg force [kN]")
    low, high = float(np.min(leg_force)), float(np.max(leg_force))
    pad = max(0.5, 0.3 * (high - low) / 1e3)
    bottom, top = min(low / 1e3 - pad, 0.0), max(high / 1e3 + pad, 0.0)
    axes[2].set_ylim(bottom, top)
    # only the limit lines on this scale are drawn, and keyed (one off it had a key entry)
    drawn = [value for value in (actuator.max_force / 1e3, -actuator.max_force / 1e3)
             if bottom <= value <= top]
    limit = f"limit ±{actuator.max_force / 1e3:.0f} kN"
    for value in drawn:
        axes[2].axhline(value, color="red", ls=":", lw=1.2,
                        label=f"force {limit}" if value == drawn[0] else None)
    # the limit is said in the key or under the axis's name, never over the curves (a note
    # inside the panel sat on them when the forces were high)
    if not drawn:
        axes[2].set_ylabel(f"leg force [kN]\n({limit}, off this scale)")
    for leg in range(6):
        axes[3].plot(time, leg_length[:, leg], lw=1, color=LEG_COLOURS[leg])
    for value in (actuator.min_length, actuator.max_length):  # the panel's scale holds both
        axes[3].axhline(value, color="red", ls=":", lw=1.2,
                        label="stroke limit" if value == actuator.min_length else None)
    limited = np.asarray(limited, dtype=bool)
    if limited.any():
        axes[3].fill_between(time, actuator.min_length, actuator.max_length, where=limited,
                             color="red", alpha=0.15, label="safety layer acting")
    axes[3].set_ylabel("leg length [m]")
    if perceived is not None:
        flight, cue = perceived
        for i, axis in enumerate("xyz"):
            axes[4].plot(time, flight.specific_force[:, i], "--", color=colours[i], lw=1,
                         label=f"flight model f_{axis}")
            axes[4].plot(time, cue.specific_force[:, i], color=colours[i], lw=1.4,
                         label=f"cue f_{axis}")
        for i, axis in enumerate("pqr"):
            axes[5].plot(time, np.degrees(flight.angular_rate[:, i]), "--", color=colours[i],
                         lw=1, label=f"flight model {axis}")
            axes[5].plot(time, np.degrees(cue.angular_rate[:, i]), color=colours[i], lw=1.4,
                         label=f"cue {axis}")
        axes[4].set_ylabel("perceived specific force\n(otoliths) [m/s²]")
        axes[5].set_ylabel("perceived rate\n(canals) [°/s]")
    axes[-1].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
        _key_above(ax)
    if title:
        figure.suptitle(title)
    return figure


def _key_above(axis) -> None:
    """The panel's key in one row just above it, outside its data area (the legs' key also
    serves the lengths below, which share the colours)."""
    handles, labels = axis.get_legend_handles_labels()
    axis.legend(handles, labels, ncol=len(labels), fontsize=8, loc="lower center",
                bbox_to_anchor=(0.5, 1.0), frameon=False, borderaxespad=0.2)
