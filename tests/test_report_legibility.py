"""What the OMCT and cueing reports show can be read: the OMCT table keeps its values apart and
leaves out the frequencies not run, the OMCT figure draws the phase the table prints, keeps its
key off the plots and every point inside its axes, and the cueing figure names the legs."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hexamodel import AircraftMotion, Platform, WashoutParameters
from hexamodel.cli.omct import table_lines
from hexamodel.cueing.omct import FREQUENCIES, TESTS, OmctOptions, run_omct

#: Three frequencies (1.58, 2.51 and 15.8 rad/s; between the first two the phase of test 4
#: wraps), the commanded chain: about a second.
RUN = (6, 7, 11)


@pytest.fixture(scope="module")
def result():
    return run_omct(Platform.default(), WashoutParameters(),
                    options=OmctOptions(chain="commanded"), workers=1, frequencies=RUN)


def cells(line: str) -> list[str]:
    """The values of a table row after its 16-character label."""
    return line[16:].split()


def test_the_table_leaves_out_the_frequencies_not_run(result):
    lines = table_lines(result)
    text = "\n".join(lines)
    assert "nan" not in text
    assert cells(lines[1]) == [f"{FREQUENCIES[k]:.3g}" for k in RUN]
    assert lines[-1].startswith("not run: 0.1, 0.158") and "(k = 0 1 2 3 4 5 8 9 10)" in text
    for i in range(len(TESTS)):
        gains, phases = cells(lines[2 + 2 * i]), cells(lines[3 + 2 * i])
        assert [float(g.rstrip("*")) for g in gains] == pytest.approx(result.gain[i, RUN],
                                                                      rel=5e-3)
        assert [g.endswith("*") for g in gains] == list(result.limited[i, RUN])
        assert [float(p.rstrip("°")) for p in phases] == pytest.approx(
            result.phase_deg[i, RUN], abs=0.5)


def test_long_starred_values_stay_apart_and_a_point_not_run_says_so(result):
    # the widest numbers .3g prints, every one limited, and one point of a run column missing
    gain = np.full_like(result.gain, np.nan)
    gain[:, RUN] = -1.23456e-05
    gain[4, 11] = np.nan
    crowded = dataclasses.replace(result, gain=gain,
                                  limits=tuple(tuple(("safety",) for _ in row)
                                               for row in result.limits))
    lines = table_lines(crowded)
    for i in range(len(TESTS)):
        expected = ["-1.23e-05*"] * 3 if i != 4 else ["-1.23e-05*"] * 2 + ["not", "run"]
        assert cells(lines[2 + 2 * i]) == expected
    widths = {len(line) for line in lines[1:-1] if line.strip()}
    assert max(widths) <= 16 + 11 * len(RUN)  # one column per frequency run, no wider


@pytest.fixture(scope="module")
def figure(result):
    pytest.importorskip("matplotlib")
    from hexamodel.plotting.omct import omct_figure

    figure = omct_figure(result)
    figure.draw_without_rendering()
    return figure


def pairs(figure):
    """(gain axis, phase axis) of each test, in the figure's order."""
    axes = figure.axes
    return list(zip(axes[::2], axes[1::2], strict=True))


def test_the_figure_draws_the_phase_the_table_prints(figure, result):
    from hexamodel.plotting.omct import PHASE_CONVENTION

    assert len(pairs(figure)) == len(TESTS)
    for i, (gain_axis, phase_axis) in enumerate(pairs(figure)):
        line = phase_axis.get_lines()[0]
        drawn = np.asarray(line.get_ydata(), dtype=float)
        np.testing.assert_array_equal(drawn[np.isfinite(drawn)], result.phase_deg[i, RUN])
        np.testing.assert_array_equal(gain_axis.get_lines()[0].get_ydata(),
                                      result.gain[i, RUN])
    assert abs(result.phase_deg[3, 7] - result.phase_deg[3, 6]) > 180  # a wrap is shown
    (key,) = figure.legends
    assert any(text.get_text().endswith(PHASE_CONVENTION) for text in key.get_texts())
    assert "(−180°, 180°]" in PHASE_CONVENTION


def test_a_wrapped_phase_breaks_the_line_instead_of_crossing_the_plot():
    from hexamodel.plotting.omct import wrapped_phase_line

    line = wrapped_phase_line(np.array([-150.0, -175.0, 170.0, 150.0]))
    np.testing.assert_array_equal(line[[0, 1, 3, 4]], [-150.0, -175.0, 170.0, 150.0])
    assert np.isnan(line[2])


def test_the_key_covers_no_plot_and_every_point_lies_inside_its_axes(figure):
    assert_legible(figure)


def assert_legible(figure):
    """The key covers no axes, and every point lies inside its axes (marker and all)."""
    renderer = figure._get_renderer()
    (key,) = figure.legends
    box = key.get_window_extent(renderer)
    for axis in figure.axes:
        assert not box.overlaps(axis.get_window_extent(renderer))
    for gain_axis, phase_axis in pairs(figure):
        for axis in (gain_axis, phase_axis):
            frame = axis.get_window_extent(renderer)
            for line in axis.get_lines():
                xy = np.column_stack([line.get_xdata(), line.get_ydata()]).astype(float)
                xy = xy[np.all(np.isfinite(xy), axis=1)]
                if not xy.size:
                    continue
                points = axis.transData.transform(xy)
                # the marker's half size in pixels, so no marker is cut by the frame
                half = line.get_markersize() / 72 * figure.dpi / 2
                assert np.all(points[:, 0] - half >= frame.x0 - 1e-6)
                assert np.all(points[:, 0] + half <= frame.x1 + 1e-6)
                assert np.all(points[:, 1] - half >= frame.y0 - 1e-6), axis.get_title()
                assert np.all(points[:, 1] + half <= frame.y1 + 1e-6), axis.get_title()


@pytest.mark.parametrize("tests", [(1,), (2, 4, 7), (9, 10)])
def test_the_figure_draws_only_the_tests_run(tests):
    """--tests a subset: a panel per test run, in order, none empty (it drew all ten, nine
    empty for one test), legible, and a figure of that many rows (about 3.5 in a row; the
    ten tests' is 19 in high)."""
    pytest.importorskip("matplotlib")
    from hexamodel.plotting.omct import omct_comparison_figure, omct_figure, panel_title

    some = run_omct(Platform.default(), WashoutParameters(),
                    options=OmctOptions(chain="commanded"), workers=1, frequencies=(8, 11),
                    tests=tests)
    for figure in (omct_figure(some), omct_comparison_figure({"a": some, "b": some})):
        figure.draw_without_rendering()
        drawn = pairs(figure)
        assert [gain.get_title() for gain, _ in drawn] == [
            panel_title(TESTS[n - 1]) for n in tests]
        for (gain_axis, phase_axis), n in zip(drawn, tests, strict=True):
            np.testing.assert_array_equal(gain_axis.get_lines()[0].get_ydata(),
                                          some.gain[n - 1, [8, 11]])
            assert len(phase_axis.get_lines()[0].get_ydata()) >= 2
        assert_legible(figure)
        rows = -(-len(tests) // 2)
        assert figure.get_figheight() == pytest.approx(1.425 + 3.515 * rows)
        # the ω label under the last panel of each column, and only there
        labelled = [phase.get_xlabel() == "ω [rad/s]" for _, phase in drawn]
        assert labelled == [i % rows == rows - 1 or i == len(tests) - 1
                            for i in range(len(tests))]


def test_the_omega_axis_spans_the_omcts_frequencies_whatever_was_run(figure):
    """One frequency run (1 rad/s) is a point on the OMCT's ω axis, 0.1 to 15.8 rad/s with a
    margin of less than a step (0.2 decades) each side, in both figures (matplotlib scaled
    the axis to 0.1-10 rad/s around the point, the last frequencies off the plot); three
    run, the same axis."""
    pytest.importorskip("matplotlib")
    from hexamodel.plotting.omct import omct_comparison_figure, omct_figure

    one = run_omct(Platform.default(), WashoutParameters(),
                   options=OmctOptions(chain="commanded"), workers=1, frequencies=(5,),
                   tests=(1, 4))
    limits = set()
    for drawn in (omct_figure(one), omct_comparison_figure({"a": one, "b": one}), figure):
        drawn.draw_without_rendering()
        for axis in drawn.axes:
            low, high = axis.get_xlim()
            assert FREQUENCIES[0] / 10**0.2 < low < FREQUENCIES[0], axis.get_title()
            assert FREQUENCIES[-1] < high < FREQUENCIES[-1] * 10**0.2, axis.get_title()
            limits.add((low, high))
        if drawn is not figure:
            assert_legible(drawn)
    assert len(limits) == 1


def test_a_gain_axis_around_one_point_labels_a_few_ticks_apart():
    """One frequency run (3.98 rad/s): test 7's gain, 14.3, was drawn on 10.9-18.9 with a
    label at each of 11, 12, ... 18 (x 10^1), which touched; test 1's (0.40) had two. Each
    gain axis shows two labels at least, and its neighbours have a gap of a third of a
    label's height."""
    pytest.importorskip("matplotlib")
    from hexamodel.plotting.omct import omct_figure

    one = run_omct(Platform.default(), WashoutParameters(),
                   options=OmctOptions(chain="commanded"), workers=1, frequencies=(8,),
                   tests=(1, 7))
    assert 11 < one.gain[6, 8] < 18
    figure = omct_figure(one)
    figure.draw_without_rendering()
    renderer = figure._get_renderer()
    for gain_axis, _ in pairs(figure):
        low, high = gain_axis.get_ylim()
        labels = [label for label in (gain_axis.yaxis.get_majorticklabels()
                                      + gain_axis.yaxis.get_minorticklabels())
                  if label.get_text() and low <= label.get_position()[1] <= high]
        assert len(labels) >= 2, gain_axis.get_title()
        boxes = sorted((label.get_window_extent(renderer) for label in labels),
                       key=lambda box: box.y0)
        for below, above in zip(boxes[:-1], boxes[1:], strict=True):
            assert above.y0 - below.y1 >= below.height / 3, gain_axis.get_title()


def test_gain_units_put_compound_units_in_parentheses():
    from hexamodel.plotting.omct import gain_unit

    units = {test.number: gain_unit(test) for test in TESTS}
    assert units[1] == units[4] == "1"
    assert units[7] == "(m/s²)/rad"
    assert units[9] == "rad/(m/s²)"


def test_the_cue_plot_names_the_six_legs_outside_their_panel(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    import hexamodel.plotting.cueing as plotting
    from hexamodel.cli import main
    from hexamodel.io.aircraft_files import write_aircraft_motion

    t = np.arange(300) * 0.01
    force = np.column_stack([np.sin(t), 0.5 * np.sin(2 * t), -9.80665 + 0 * t])
    rate = np.column_stack([0.1 * np.sin(t), 0.05 * np.sin(3 * t), 0 * t])
    write_aircraft_motion(tmp_path / "gentle.csv", AircraftMotion(t, force, rate))
    figures = []
    original = plotting.cueing_figure

    def keep(*args, **kwargs):
        figures.append(original(*args, **kwargs))
        return figures[-1]

    monkeypatch.setattr(plotting, "cueing_figure", keep)
    out = tmp_path / "cue.png"
    assert main(["cue", "--motion", str(tmp_path / "gentle.csv"), "--score", "--plot",
                 str(out)]) == 0
    assert out.stat().st_size > 0
    (figure,) = figures
    renderer = figure._get_renderer()
    forces = figure.axes[2]
    # a gentle flight: the ±20 kN limit is off this panel's scale, so neither drawn nor keyed,
    # and said under the axis's name
    assert forces.get_ylabel() == "leg force [kN]\n(limit ±20 kN, off this scale)"
    legend = forces.get_legend()
    assert [text.get_text() for text in legend.get_texts()] == [
        f"leg {i}" for i in range(1, 7)]
    box = legend.get_window_extent(renderer)
    for axis in figure.axes:
        assert not box.overlaps(axis.get_window_extent(renderer))
    assert figure.get_suptitle() == "gentle"  # the flight's name
