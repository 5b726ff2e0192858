"""The 3D view under Xvfb (OpenGL through Mesa), in a subprocess on Qt's xcb platform."""

import json
import subprocess
import sys

import numpy as np
from PySide6.QtGui import QImage

SCRIPT = """
import json, sys
from PySide6.QtCore import QPoint
from hexamodel_gui.app import application, build_window, play_once_and_save
app = application()
window = build_window()
window.show()
ok = play_once_and_save(window, sys.argv[1], frames=8)
gl = window.view.gl
corner = gl.mapTo(window, QPoint(0, 0)) if gl is not None else QPoint(0, 0)
usage = window.usage.tolist()
# Redrawn only when the picture changes: not for a kilogram more at rest (the legs stay
# green), but for another base radius and another time.
drawn = []
legs = window.view._legs
set_data = legs.setData
legs.setData = lambda *args, **kwargs: (drawn.append(1), set_data(*args, **kwargs))
redraws = []
window.session.set_index(0)
for change in (lambda: window.parameters.leaf("payload.mass").setValue(
                   window.session.platform.payload.mass + 1.0),
               lambda: window.parameters.leaf("base.radius").setValue(
                   window.session.platform.geometry.base_radius + 0.01),
               lambda: window.session.set_index(len(window.session.trajectory) // 2)):
    before = len(drawn)
    change()
    redraws.append(len(drawn) - before)
print(json.dumps({
    "ok": ok, "unavailable": window.view.unavailable, "usage": usage, "redraws": redraws,
    "usage_at_rest": window.usage_history[0].tolist(),
    "rect": [corner.x(), corner.y(), gl.width(), gl.height()] if gl is not None else None,
}))
window.close()
"""


def lightness(image: QImage, rect) -> np.ndarray:
    x0, y0, width, height = rect
    return np.array([[image.pixelColor(x, y).getRgb()[:3] for x in range(x0, x0 + width, 3)]
                     for y in range(y0, y0 + height, 3)], dtype=float)


def test_the_3d_view_draws_the_platform_under_xvfb(xvfb_display, child_env, tmp_path):
    path = tmp_path / "gl.png"
    env = child_env(QT_QPA_PLATFORM="xcb", DISPLAY=xvfb_display)
    run = subprocess.run([sys.executable, "-c", SCRIPT, str(path)], env=env,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout.strip().splitlines()[-1])
    assert report["unavailable"] is None
    assert report["ok"]
    image = QImage(str(path))
    assert not image.isNull()
    pixels = lightness(image, report["rect"])
    # the 3D region is a picture, not a uniform (black or background) field
    assert pixels.mean(axis=-1).std() > 8.0
    # and the legs are drawn in their usage colours: the default trajectory keeps some leg
    # below half its range, which is drawn green
    assert min(report["usage"]) < 0.5
    red, green, blue = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    greenish = (green > 150) & (red < 120) & (blue < 140)
    assert np.count_nonzero(greenish) > 50
    assert max(report["usage_at_rest"]) < 0.5 and report["redraws"] == [0, 1, 1]
