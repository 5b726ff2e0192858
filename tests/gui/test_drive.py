"""A platform with a [drive] table: its parameters in the tree, its sizing in the summary."""

from pathlib import Path

import pytest

from hexamodel import Platform
from hexamodel.analysis.summary import summarize
from hexamodel.model.drive import DRIVE_PARAMETERS

DRIVE_TOML = Path(__file__).resolve().parents[2] / "examples" / "drive.toml"


def test_the_drive_group_and_sizing_appear_with_a_drive(window, qtbot):
    panel = window.parameters
    assert not panel.root.child("drive").opts["visible"]
    assert not window.drive.isVisibleTo(window)
    assert window.open_config(DRIVE_TOML)
    platform = window.session.platform
    assert platform.drive is not None
    assert panel.root.child("drive").opts["visible"]
    values = platform.drive.parameters()
    for info in DRIVE_PARAMETERS:
        assert panel.leaf(info.name).value() == pytest.approx(values[info.name])
    assert window.drive.isVisibleTo(window)
    sizing = summarize(window.session.result, platform).drive
    assert window.drive.cell(0, 1) == f"{sizing.rms_torque[0]:.2f}"
    assert window.drive.cell(0, 2) == "20"
    assert window.drive.verdict.text().startswith("Drive sized" if sizing.sized
                                                  else "Drive NOT sized")
    # an edit goes through the core: a weaker motor is not sized for the trajectory
    panel.leaf("drive.continuous_torque").setValue(0.5)
    assert window.session.platform.drive.continuous_torque == 0.5
    assert window.drive.verdict.text().startswith("Drive NOT sized: RMS torque")
    # the field stops at an efficiency of 1 (the table's bound); the core refuses 0, and the
    # tree says so
    panel.leaf("drive.screw_efficiency").setValue(1.5)
    assert window.session.platform.drive.screw_efficiency == 1.0
    panel.leaf("drive.screw_efficiency").setValue(0.9)
    with pytest.raises(ValueError) as refusal:
        window.session.platform.replace(**{"drive.screw_efficiency": 0.0})
    panel.leaf("drive.screw_efficiency").setValue(0.0)
    qtbot.waitUntil(lambda: not panel.busy)
    assert window.session.platform.drive.screw_efficiency == 0.9
    assert panel.message("drive.screw_efficiency") == str(refusal.value)
    # back to the default platform: no drive, the group and the sizing go away
    window.reset_platform()
    assert not panel.root.child("drive").opts["visible"]
    assert not window.drive.isVisibleTo(window)
    assert Platform.default().drive is None
