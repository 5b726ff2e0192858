"""The parameter tree edits the platform through the core, and refuses what the core refuses."""

import math

import numpy as np
import pytest

from hexamodel import PARAMETERS, Platform, WashoutParameters, simulate
from hexamodel.model.washout_parameters import WASHOUT_PARAMETERS


def test_the_tree_has_every_parameter_of_the_core_with_its_unit(window):
    panel = window.parameters
    values = Platform.default().parameters()
    for info in PARAMETERS:
        leaf = panel.leaf(info.name)
        if info.unit == "rad":
            assert leaf.value() == pytest.approx(math.degrees(values[info.name]))
            assert leaf.opts["suffix"] == "°"
        else:
            assert leaf.value() == pytest.approx(values[info.name])
            assert info.unit.split(".")[0][:1] in leaf.opts["suffix"] or info.unit == "1"


def test_angles_and_angular_rates_are_shown_and_edited_in_degrees(window, qtbot):
    """The tree shows what the FMUs' display units show (the table's): degrees and degrees per
    second; the platform and the washout keep radians."""
    panel, session = window.parameters, window.session
    shown = {"joint.base_max_angle": (90.0, "°"), "joint.platform_max_angle": (90.0, "°"),
             "washout.tilt_limit": (10.0, "°"), "washout.tilt_rate_limit": (3.0, "°/s")}
    for name, (value, suffix) in shown.items():
        assert panel.leaf(name).value() == pytest.approx(value, rel=1e-15), name
        assert panel.leaf(name).opts["suffix"] == suffix
        assert "shown in deg" in panel.leaf(name).opts["tip"]
    # break frequencies in rad/s are no angular rates: they stay in rad/s
    assert panel.leaf("washout.break_x").opts["suffix"] == "rad/s"
    assert panel.leaf("washout.break_x").value() == WashoutParameters().break_x
    panel.leaf("washout.tilt_limit").setValue(8.0)
    assert session.washout.tilt_limit == pytest.approx(math.radians(8.0), rel=1e-15)
    panel.leaf("washout.tilt_rate_limit").setValue(2.5)
    assert session.washout.tilt_rate_limit == pytest.approx(math.radians(2.5), rel=1e-15)
    panel.leaf("joint.base_max_angle").setValue(12.0)
    assert session.platform.joint_limits.base_max_angle == pytest.approx(math.radians(12.0),
                                                                         rel=1e-15)
    assert panel.message("joint.base_max_angle") == ""
    # the field stops at the validation's bound, 90 degrees, which is pi/2 exactly: no limit
    panel.leaf("joint.base_max_angle").setValue(120.0)
    assert panel.leaf("joint.base_max_angle").value() == 90.0
    assert session.platform.joint_limits.base_max_angle == math.pi / 2
    assert panel.message("joint.base_max_angle") == ""
    # a refusal puts the field back in degrees
    panel.leaf("washout.tilt_rate_limit").setValue(0.0)
    qtbot.waitUntil(lambda: not panel.busy)
    assert "washout.tilt_rate_limit must be positive" in panel.message("washout.tilt_rate_limit")
    assert panel.leaf("washout.tilt_rate_limit").value() == pytest.approx(2.5, rel=1e-15)


def test_the_fields_stop_at_the_tables_bounds(window):
    panel = window.parameters
    for info in PARAMETERS + WASHOUT_PARAMETERS:
        limits = panel.leaf(info.name).opts.get("limits")
        factor = math.degrees(1.0) if info.display_unit else 1.0
        expected = (None if info.minimum is None else info.minimum * factor,
                    None if info.maximum is None else info.maximum * factor)
        if expected == (None, None):
            assert limits is None or tuple(limits) in ((None, None),), info.name
        else:
            assert tuple(limits) == expected, info.name
    assert tuple(panel.leaf("washout.tilt_damping").opts["limits"]) == (1.0, None)
    assert tuple(panel.leaf("payload.Ixy").opts.get("limits") or (None, None)) == (None, None)


def test_editing_a_parameter_changes_the_forces_as_the_core_predicts(window, qtbot):
    session = window.session
    before = session.platform
    window.parameters.leaf("payload.mass").setValue(1100.0)
    expected = simulate(before.replace(**{"payload.mass": 1100.0}), session.trajectory)
    assert session.platform.payload.mass == 1100.0
    np.testing.assert_array_equal(session.result.forces, expected.forces)
    # a lighter payload needs less force to hold up: the static part of every leg drops
    assert np.mean(session.result.forces) < np.mean(simulate(before, session.trajectory).forces)
    # and the force plot shows the new forces (in kN)
    y = window.plots.plots["forces"].curves[2].yData
    np.testing.assert_allclose(y, expected.forces[:, 2] / 1000.0)
    assert window.parameters.message("payload.mass") == ""


def test_editing_the_stroke_moves_the_limit_lines(window):
    window.parameters.leaf("actuator.max_length").setValue(2.3)
    lines = window.plots.plots["lengths"].limits
    assert sorted(line.value() for line in lines) == pytest.approx([1.606, 2.3])


@pytest.mark.parametrize(("name", "value"), [
    ("payload.Izz", 5000.0),       # breaks the triangle inequality of the moments
    ("neutral_height", 2.5),       # puts the neutral pose beyond the stroke
    ("actuator.min_length", 2.5),  # longer than the longest
])
def test_an_invalid_value_is_refused_with_the_cores_message(window, qtbot, name, value):
    session = window.session
    before = session.platform
    forces = session.result.forces.copy()
    with pytest.raises(ValueError) as refusal:
        before.replace(**{name: value})
    window.parameters.leaf(name).setValue(value)
    qtbot.waitUntil(lambda: not window.parameters.busy)
    assert session.platform is before
    np.testing.assert_array_equal(session.result.forces, forces)
    assert window.parameters.message(name) == str(refusal.value)
    assert window.parameters.leaf(name).value() == before.parameters()[name]
    assert str(refusal.value) in window.parameters.refusal.text()


def test_a_negative_mass_is_refused(window, qtbot):
    before = window.session.platform
    window.parameters.leaf("payload.mass").setValue(-5.0)
    qtbot.waitUntil(lambda: not window.parameters.busy)
    assert window.session.platform is before
    assert "payload.mass" in window.parameters.message("payload.mass")


def test_reset_brings_back_the_default_platform(window):
    window.parameters.leaf("gravity").setValue(3.7)
    assert window.session.platform.gravity == 3.7
    window.reset_platform()
    assert window.session.platform == Platform.default()
    assert window.parameters.leaf("gravity").value() == Platform.default().gravity


def _hidden_reset_buttons(panel) -> list[str]:
    """The fields whose reset button is not wholly inside the tree's viewport (under the
    scroll bar, or beyond the right edge) once the tree has scrolled down to the field."""
    from PySide6.QtCore import QPoint, QRect
    from PySide6.QtWidgets import QApplication

    viewport = panel.tree.viewport()
    hidden = []
    for info in PARAMETERS + WASHOUT_PARAMETERS:
        item = next(iter(panel.leaf(info.name).items))
        panel.tree.scrollToItem(item)
        QApplication.processEvents()
        button = item.defaultBtn
        where = QRect(button.mapTo(viewport, QPoint(0, 0)), button.size())
        if not (button.isVisible() and viewport.rect().contains(where)):
            hidden.append(f"{info.name}: {where} in {viewport.rect()}")
    return hidden


@pytest.mark.parametrize("case", ["default size", "narrowest dock", "with a message"])
def test_every_reset_button_is_wholly_inside_the_tree(window, qtbot, case):
    from PySide6.QtCore import Qt
    from PySide6.QtWidgets import QDockWidget

    panel = window.parameters
    if case == "narrowest dock":
        dock = window.findChild(QDockWidget, "parameters")
        window.resizeDocks([dock], [1], Qt.Orientation.Horizontal)
        qtbot.waitUntil(lambda: dock.width() < 450)
    elif case == "with a message":  # the refusal's column opens to the right of the buttons
        panel.leaf("payload.Izz").setValue(5000.0)
        qtbot.waitUntil(lambda: not panel.busy)
        assert panel.message("payload.Izz")
    assert panel.tree.verticalScrollBar().isVisible()  # the tree is longer than the window
    assert _hidden_reset_buttons(panel) == []


def _joint_circle(radius, offset):
    """Radius and angle [deg] of the circle through a joint pair (written out for the test)."""
    return np.sqrt(radius**2 + offset**2), np.degrees(np.arctan2(offset, radius))


def test_the_joint_circles_are_shown_read_only_and_follow_the_parameters(window):
    panel = window.parameters
    values = Platform.default().parameters()
    for part in ("base", "platform"):
        radius, angle = _joint_circle(values[f"{part}.radius"], values[f"{part}.pair_offset"])
        assert panel.leaf(f"{part}.joint_circle_radius").value() == pytest.approx(radius)
        assert panel.leaf(f"{part}.joint_angle").value() == pytest.approx(angle)
        for name in (f"{part}.joint_circle_radius", f"{part}.joint_angle"):
            leaf = panel.leaf(name)
            assert leaf.readonly() and leaf.opts["enabled"]
            widget = next(iter(leaf.items)).widget
            assert widget.isReadOnly() or not widget.isEnabled()
    # the default layout: joints on circles of 1.6 m and 1.1 m (platform.py)
    assert panel.leaf("base.joint_circle_radius").value() == pytest.approx(1.6)
    assert panel.leaf("platform.joint_circle_radius").value() == pytest.approx(1.1)
    # an edit of a source parameter moves them; the platform is only changed by the edit
    panel.leaf("base.pair_offset").setValue(1.2)
    radius, angle = _joint_circle(values["base.radius"], 1.2)
    assert window.session.platform.parameters()["base.pair_offset"] == 1.2
    assert panel.leaf("base.joint_circle_radius").value() == pytest.approx(radius)
    assert panel.leaf("base.joint_angle").value() == pytest.approx(angle)
    panel.leaf("platform.radius").setValue(0.9 * values["platform.radius"])
    assert window.session.platform.parameters()["platform.radius"] == pytest.approx(
        0.9 * values["platform.radius"])
    radius, angle = _joint_circle(0.9 * values["platform.radius"], values["platform.pair_offset"])
    assert panel.leaf("platform.joint_circle_radius").value() == pytest.approx(radius)
    assert panel.leaf("platform.joint_angle").value() == pytest.approx(angle)
    # setting a derived value does not touch the platform
    before = window.session.platform
    panel.leaf("base.joint_angle").setValue(45.0)
    assert window.session.platform is before


def test_every_field_shows_the_sessions_values_after_each_change(window, qtbot):
    """The panel sets again only the fields whose values changed: after an edit, a change of
    several values from elsewhere, a refusal and another edit, each field shows the
    session's value."""
    from hexamodel_gui.parameter_panel import display_factor

    panel, session = window.parameters, window.session

    def assert_shown():
        values = {**session.platform.parameters(), **session.washout.parameters()}
        for name, value in values.items():
            assert panel.leaf(name).value() == pytest.approx(value * display_factor(name),
                                                             rel=1e-12), name

    panel.leaf("payload.mass").setValue(1234.0)
    assert_shown()
    session.set_platform(session.platform.replace(**{"gravity": 9.0,
                                                     "actuator.max_length": 2.3}))
    assert session.platform.gravity == 9.0
    assert_shown()
    panel.leaf("payload.mass").setValue(-5.0)
    qtbot.waitUntil(lambda: not panel.busy)
    assert_shown()
    panel.leaf("actuator.max_force").setValue(25000.0)
    assert session.platform.actuator.max_force == 25000.0
    assert_shown()
