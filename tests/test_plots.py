"""The figures: legends outside the data, limit lines in the legend, workspace panels that
state their slice's value and share their angle range, the envelope table's units."""

from __future__ import annotations

import numpy as np
import pytest

from hexamodel import Platform, simulate
from hexamodel.trajectories.trajectory import sine

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def simulation_figure():
    from hexamodel.plotting.simulation import plot_simulation

    platform = Platform.default()
    motion = sine(platform.neutral_pose, [0.1, 0.1, 0.08, 0.1, 0.1, 0.1], 0.5, 4.0, 100.0)
    figure = plot_simulation(simulate(platform, motion))
    figure.draw_without_rendering()
    return figure


def _legend_texts(legend):
    return [text.get_text() for text in legend.get_texts()]


def test_the_simulation_figures_legends_do_not_cover_the_panels(simulation_figure):
    renderer = simulation_figure._get_renderer()
    panels = [axis for axis in simulation_figure.axes]
    legends = [axis.get_legend() for axis in panels if axis.get_legend() is not None]
    assert legends  # the pose and the legs have one each
    for legend in legends:
        box = legend.get_window_extent(renderer)
        for axis in panels:
            assert not box.overlaps(axis.get_window_extent(renderer)), _legend_texts(legend)
    pose = simulation_figure.axes[0].get_legend()
    assert _legend_texts(pose) == ["x [m]", "y [m]", "z [m]", "roll [deg]", "pitch [deg]",
                                   "yaw [deg]"]


def test_the_limit_lines_have_a_legend_entry(simulation_figure):
    legs = simulation_figure.axes[1].get_legend()
    assert _legend_texts(legs) == [*(f"leg {i}" for i in range(1, 7)), "limit"]
    handle = legs.legend_handles[-1]
    assert handle.get_linestyle() == "--"


def test_the_orientation_workspace_figure_states_its_slices_and_shares_its_angles(
        tmp_path, monkeypatch):
    # `hexamodel workspace --position`: an even number of grid points puts no cell centre at
    # 0, where the slices are meant to be.
    import hexamodel.plotting.workspace as plotting
    from hexamodel.cli import main

    figures = []
    original = plotting.plot_workspace

    def keep(*args, **kwargs):
        figures.append(original(*args, **kwargs))
        return figures[-1]

    monkeypatch.setattr(plotting, "plot_workspace", keep)
    out = tmp_path / "orientation.png"
    assert main(["workspace", "--position", "0,0,0", "--points", "10", "--out", str(out)]) == 0
    (figure,) = figures
    panels = [axis for axis in figure.axes if axis.get_title()]
    assert [axis.get_title() for axis in panels] == [
        "roll-pitch plane at yaw = 0°", "roll-yaw plane at pitch = 0°",
        "pitch-yaw plane at roll = 0°"]
    ranges = {(tuple(np.round(axis.get_xlim(), 9)), tuple(np.round(axis.get_ylim(), 9)))
              for axis in panels}
    assert len(ranges) == 1  # one angle range, both axes of every panel
    ((x_range, y_range),) = ranges
    assert x_range == y_range


def test_a_slice_title_states_its_own_value():
    from hexamodel.analysis.workspace import orientation_slice, workspace_slice
    from hexamodel.plotting.workspace import slice_title

    platform = Platform.default()
    tilted = orientation_slice(platform, ("roll", "yaw"), np.radians(-3.0), points=5,
                               bounds=[[-0.2, 0.2], [-0.2, 0.2]])
    assert slice_title(tilted) == "roll-yaw plane at pitch = -3°"
    raised = workspace_slice(platform, "xy", 0.05, np.radians([0.0, 5.0, 0.0]), points=5,
                             bounds=[[-0.2, 0.2], [-0.2, 0.2]])
    assert slice_title(raised) == "x-y plane at z = 0.05 m, pitch = 5°"


def test_the_tuning_convergence_shows_every_trial_and_counts_them_whole():
    from hexamodel.plotting.tuning import plot_convergence

    # a 2-trial run: the start, then a worse set, in the axes' upper right corner (where the
    # legend sat, over it)
    objective = np.array([0.2524, 0.2703])
    figure = plot_convergence(objective, np.array([True, True]), np.array([0.2524, 0.2524]),
                              0.2524)
    figure.draw_without_rendering()
    renderer = figure._get_renderer()
    (axis,) = figure.axes
    legends = [*figure.legends, *([axis.get_legend()] if axis.get_legend() else [])]
    assert len(legends) == 1
    box = legends[0].get_window_extent(renderer)
    assert not box.overlaps(axis.get_window_extent(renderer))
    ticks = [t for t in axis.get_xticks() if axis.get_xlim()[0] <= t <= axis.get_xlim()[1]]
    assert ticks and all(float(t).is_integer() for t in ticks), ticks


@pytest.mark.parametrize("count", [2, 3])
def test_the_pareto_figures_key_covers_no_panel(count):
    """design's pareto.png: the key sat inside the axis, over the feasible designs' points
    (docs/design-pareto.png: its lower right corner)."""
    from types import SimpleNamespace

    from hexamodel.plotting.design import plot_pareto

    objectives = [SimpleNamespace(name=f"o{k}", unit="1", maximise=k == 1) for k in range(count)]
    rng = np.random.default_rng(3)
    feasible = rng.uniform(0.0, 1.0, (200, count))  # points everywhere, corners included
    front = rng.uniform(0.0, 0.3, (6, count))
    figure = plot_pareto(objectives, front, np.full(count, 0.9), feasible)
    figure.draw_without_rendering()
    renderer = figure._get_renderer()
    assert all(axis.get_legend() is None for axis in figure.axes)
    (legend,) = figure.legends
    assert _legend_texts(legend) == ["feasible designs evaluated", "Pareto front",
                                     "starting design"]
    box = legend.get_window_extent(renderer)
    for axis in figure.axes:
        assert not box.overlaps(axis.get_window_extent(renderer))
    assert not box.overlaps(figure._suptitle.get_window_extent(renderer))
    inside = figure.bbox
    assert inside.x0 <= box.x0 and box.x1 <= inside.x1 and inside.y0 <= box.y0


def _sine_surge_figure(force_scale: float = 1.0, limited_from: float = 15.0):
    """The cueing figure of a sine surge on the default platform, its leg forces scaled by
    ``force_scale``, the safety layer acting after ``limited_from`` s."""
    from hexamodel import MotionCueing
    from hexamodel.cueing.perception import perceive
    from hexamodel.plotting.cueing import cueing_figure

    platform = Platform.default()
    t = np.arange(2000) * 0.01
    force = np.column_stack([np.sin(0.5 * t), 0 * t, -platform.gravity + 0 * t])
    rate = np.zeros_like(force)
    result = MotionCueing(platform, dt=0.01).run(force, rate)
    pose = platform.neutral_pose + result.pose  # the command is relative to neutral
    legs = platform.inverse_dynamics(pose, np.zeros_like(pose), np.zeros_like(pose))
    lengths = platform.inverse_kinematics(pose)
    perceived = tuple(perceive(f, w, 0.01, platform.gravity) for f, w in (
        (force, rate), (result.cue_specific_force, result.cue_angular_rate)))
    figure = cueing_figure(t, force, rate, result.cue_specific_force, result.cue_angular_rate,
                           legs * force_scale, lengths, t > limited_from, platform,
                           "sine surge", perceived)
    figure.draw_without_rendering()
    return figure, platform, legs


def test_the_cueing_figures_keys_cover_no_panel_and_no_title():
    # A sine surge peaks where the keys used to sit (each panel's upper right, inside it):
    # the flight model's f_x and the cue's pitch rate ran under them.
    figure, _, _ = _sine_surge_figure()  # a stretch with the safety layer's band and its key
    renderer = figure._get_renderer()
    panels = figure.axes
    keys = [axis.get_legend() for axis in panels]
    assert all(key is not None for key in keys)  # six panels, six keys
    assert _legend_texts(keys[3]) == ["stroke limit", "safety layer acting"]
    assert figure.get_suptitle() == "sine surge"
    title = figure._suptitle.get_window_extent(renderer)
    for key in keys:
        box = key.get_window_extent(renderer)
        assert not box.overlaps(title), _legend_texts(key)
        for axis in panels:
            assert not box.overlaps(axis.get_window_extent(renderer)), _legend_texts(key)


@pytest.mark.parametrize("force_scale", [1.0, 6.0])
def test_the_cueing_figures_limit_keys_name_lines_on_their_panels(force_scale):
    # The force panel keyed a "force limit" whose line was off its scale (±20 kN over legs
    # of about 3.5 kN), and the stroke lines the reader saw had no key. Scaled by 6 the legs
    # peak near 21 kN, past the limit: its line is on the scale and keyed.
    figure, platform, legs = _sine_surge_figure(force_scale, limited_from=np.inf)
    actuator = platform.actuator
    forces, lengths = figure.axes[2], figure.axes[3]
    over = force_scale * np.abs(legs).max() > actuator.max_force
    assert over == (force_scale > 1)  # the two cases are the two sides of the limit
    limit = f"limit ±{actuator.max_force / 1e3:.0f} kN"
    assert _legend_texts(forces.get_legend())[-1:] == ([f"force {limit}"] if over
                                                       else ["leg 6"])
    # the limit is said in the key, or under the axis's name when off the scale: no note
    # inside the panel, where it sat on the curves of high forces
    assert not forces.texts
    assert (f"({limit}, off this scale)" in forces.get_ylabel()) == (not over)
    assert _legend_texts(lengths.get_legend()) == ["stroke limit"]  # no band: no band's key
    for panel in (forces, lengths):
        bottom, top = panel.get_ylim()
        dotted = [line for line in panel.get_lines() if line.get_linestyle() == ":"]
        for line in dotted:  # every limit line drawn is on the panel's scale
            assert all(bottom <= y <= top for y in line.get_ydata()), panel.get_ylabel()
        keyed = [line for line in dotted if not line.get_label().startswith("_")]
        assert len(keyed) == (1 if dotted else 0)
    assert sorted(line.get_ydata()[0] for line in lengths.get_lines()
                  if line.get_linestyle() == ":") == [actuator.min_length, actuator.max_length]
    assert len([line for line in forces.get_lines() if line.get_linestyle() == ":"]) == over
