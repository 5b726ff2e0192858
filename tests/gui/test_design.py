"""The Design tab: the Pareto front of a ``hexamodel design --out`` folder (from the menu, the
tab's *Open…* or ``--design DIR``), and a clicked design loaded into the editor."""

import json

import numpy as np
import pytest

from hexamodel import Platform


@pytest.fixture
def design_folder(tmp_path):
    """A folder as DesignResult.save writes it: two Pareto designs, the start's values."""
    folder = tmp_path / "run"
    folder.mkdir()
    radii = (1.10, 1.15)
    objectives = ((7100.0, 0.30), (7300.0, 0.60))
    rows = ["design,base.radius,peak_force,workspace_volume,dominates_start"]
    designs = []
    for k, (radius, (force, volume)) in enumerate(zip(radii, objectives, strict=True), 1):
        name = f"design-{k:03d}.toml"
        Platform.default().replace(**{"base.radius": radius}).to_file(folder / name)
        rows.append(f"{name},{radius!r},{force!r},{volume!r},{str(k == 1).lower()}")
        designs.append({"file": name, "objectives": {"peak_force": force,
                                                     "workspace_volume": volume}})
    (folder / "pareto.csv").write_text("\n".join(rows) + "\n")
    (folder / "comparison.json").write_text(json.dumps({
        "objectives": [{"name": "peak_force", "unit": "N", "sense": "min"},
                       {"name": "workspace_volume", "unit": "m3", "sense": "max"}],
        "start": {"objectives": {"peak_force": 7618.0, "workspace_volume": 0.254}},
        "designs": designs,
    }))
    return folder


def test_the_front_is_drawn_and_a_clicked_design_is_loaded(window, design_folder):
    dialog = window.design
    assert "No design result open" in dialog.info.text()
    assert window.open_design_result(design_folder)
    assert window.right.currentWidget() is dialog and dialog.isVisible()
    x, y = dialog.front.getData()
    np.testing.assert_array_equal(x, [7100.0, 7300.0])
    np.testing.assert_array_equal(y, [0.30, 0.60])
    assert list(zip(*dialog.start.getData(), strict=True)) == [(7618.0, 0.254)]
    assert dialog.info.text() == "2 Pareto designs, 1 dominates the start."
    # the axes can be swapped
    dialog.x_axis.setCurrentIndex(1)
    dialog.y_axis.setCurrentIndex(0)
    np.testing.assert_array_equal(dialog.front.getData()[0], [0.30, 0.60])
    # a click on the second design loads its TOML through the session
    point = dialog.front.points()[1]
    dialog.front.sigClicked.emit(dialog.front, [point], None)
    assert window.session.platform == Platform.from_file(design_folder / "design-002.toml")
    assert window.session.platform.parameters()["base.radius"] == pytest.approx(1.15)
    assert window.parameters.leaf("base.radius").value() == pytest.approx(1.15)
    assert dialog.chosen.getData()[0].tolist() == [0.60]
    assert "design-002.toml" in dialog.info.text()


def test_a_folder_that_is_not_a_design_result_is_refused(window, tmp_path):
    assert not window.open_design_result(tmp_path)
    assert "no pareto.csv" in window.last_error
    assert window.design.design is None


def test_the_command_line_opens_a_design_result_in_the_design_tab(adopt_window, design_folder,
                                                                   tmp_path):
    # what --screenshot --design DIR (and --tab design) reach: the tab, by its name
    from hexamodel_gui.app import build_window

    window = adopt_window(build_window(design=design_folder))
    assert window.right.currentWidget() is window.design
    assert window.design.design.folder == design_folder
    window.show_tab("omct")
    window.show_tab("design")
    assert window.right.currentWidget() is window.design
    assert "Design" in window.tab_names()
    window.close()
    with pytest.raises(ValueError, match="--design: .*no pareto.csv"):
        build_window(design=tmp_path)


def test_a_design_at_the_start_is_drawn_over_its_star(window, design_folder):
    """Every Pareto design the label counts shows its dot: a design with the start's
    objectives (the front can hold the start itself) was hidden under the start's star, so
    the tab said "3 Pareto designs" and showed 2 dots."""
    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QColor

    from hexamodel_gui.design_view import DOMINATING_BRUSH, FRONT_BRUSH, START_BRUSH

    pareto = design_folder / "pareto.csv"
    Platform.default().to_file(design_folder / "design-003.toml")
    pareto.write_text(pareto.read_text() + "design-003.toml,1.0285,7618.0,0.254,false\n")
    dialog = window.design
    assert window.open_design_result(design_folder)
    window.resize(1200, 800)
    window.show()
    dialog.plot.autoRange()
    assert dialog.info.text() == "3 Pareto designs, 1 dominates the start."
    image = dialog.plot.grab().toImage()
    ratio = image.devicePixelRatio()
    view = dialog.plot.getPlotItem().getViewBox()
    known = {name: np.array(brush.color().getRgb()[:3], dtype=float) for name, brush in (
        ("front", FRONT_BRUSH), ("dominating", DOMINATING_BRUSH), ("start", START_BRUSH))}

    def seen(x: float, y: float) -> str:
        """Which marker's fill is nearest the colour at the point (the grid's faint lines
        and the antialiasing blend in a little)."""
        at = dialog.plot.mapFromScene(view.mapViewToScene(QPointF(x, y)))
        pixel = QColor(image.pixel(int(at.x() * ratio), int(at.y() * ratio)))
        rgb = np.array(pixel.getRgb()[:3], dtype=float)
        return min(known, key=lambda name: np.linalg.norm(known[name] - rgb))

    x, y = dialog.front.getData()
    assert [seen(*point) for point in zip(x, y, strict=True)] == [
        "dominating", "front", "front"]
