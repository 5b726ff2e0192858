"""The 3D view: base, platform, the six legs coloured by their limit usage, and the frames.

Where OpenGL cannot be had (Qt's offscreen platform, no PyOpenGL, no GL context), a label
says so in place of the view and everything else works.

The scene is drawn in a window of its own (a ``QOpenGLWindow``, embedded by
``QWidget.createWindowContainer``), not in a ``QOpenGLWidget``: a widget window that holds a
``QOpenGLWidget`` is composed through OpenGL as a whole, so that every repaint of any of its
widgets (a plot after an edit, the summary) goes through the GL path, which with software
OpenGL (Mesa's llvmpipe, Xvfb) costs tens of milliseconds. In a window of its own the 3D view is
rendered only when its scene changes, and the rest of the main window paints as plain
widgets.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QRect, Qt
from PySide6.QtGui import QFont, QGuiApplication, QImage, QOpenGLContext, QSurfaceFormat
from PySide6.QtWidgets import QLabel, QVBoxLayout, QWidget

from hexamodel import Platform
from hexamodel.kinematics.legs import leg_geometry

from .display import usage_colours

#: Qt platforms on which OpenGL windows cannot work.
NO_GL_PLATFORMS = {"offscreen", "minimal", "vnc"}


def opengl_unavailable_reason() -> str | None:
    """Why the 3D view cannot be shown here, or ``None`` if it can."""
    platform = QGuiApplication.platformName()
    if platform in NO_GL_PLATFORMS:
        return f"Qt platform {platform!r} has no OpenGL"
    try:
        import pyqtgraph.opengl  # noqa: F401
    except ImportError as error:
        return f"pyqtgraph.opengl cannot be loaded ({error}); install PyOpenGL"
    context = QOpenGLContext()
    if not context.create():
        return "no OpenGL context could be created"
    return None


def _fan(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of a polygon through ``points`` (n, 3), fanned from its centre."""
    vertices = np.vstack([points.mean(axis=0), points])
    n = len(points)
    faces = np.array([[0, 1 + i, 1 + (i + 1) % n] for i in range(n)])
    return vertices, faces


def _outline(points: np.ndarray) -> np.ndarray:
    """A closed polyline through ``points`` ordered by angle about their centre."""
    centre = points.mean(axis=0)
    order = np.argsort(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]))
    return points[order]


def frame_lines(origin: np.ndarray, rotation: np.ndarray, length: float):
    """Segments and RGBA colours of a frame's x (red), y (green), z (blue) axes."""
    ends = origin + length * rotation.T
    segments = np.vstack([[origin, end] for end in ends])
    colours = np.repeat(np.array([[0.9, 0.15, 0.15, 1], [0.15, 0.75, 0.2, 1],
                                  [0.2, 0.4, 0.95, 1]]), 2, axis=0)
    return segments, colours


def _ball(gl, radius: float, colour):
    """A small shaded sphere (a GLMeshItem placed with :func:`_place`)."""
    mesh = gl.MeshData.sphere(rows=10, cols=16, radius=radius)
    return gl.GLMeshItem(meshdata=mesh, smooth=True, color=colour, shader="shaded",
                         glOptions="opaque")


def _place(item, position: np.ndarray) -> None:
    item.resetTransform()
    item.translate(*map(float, position))


class PlatformView(QWidget):
    """The platform in 3D (or a label saying why not). Call :meth:`show_state` to redraw."""

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        self.unavailable = opengl_unavailable_reason()
        self.gl = None     # the widget that holds the scene, or None without OpenGL
        self.scene = None  # the scene's GL window (its items, camera and frames)
        self._drawn: tuple | None = None  # what the scene shows (see show_state)
        if self.unavailable is None:
            self._build_scene()
            layout.addWidget(self.gl, stretch=1)
            caption = QLabel("Leg colour, nearer of stroke end and force limit: "
                             "<span style='color:#2c9a44'>■</span> &lt;50 % "
                             "<span style='color:#e0b000'>■</span> 75 % "
                             "<span style='color:#d01818'>■</span> 100 % "
                             "<span style='color:#ff00cc'>■</span> beyond · "
                             "<span style='color:#ff8c00'>●</span> payload centre of mass · "
                             "drag to orbit, wheel to zoom")
            caption.setWordWrap(True)
            caption.setStyleSheet("color: #444; font-size: 8pt;")
            layout.addWidget(caption)
        else:
            label = QLabel(f"3D view not available: {self.unavailable}.\n"
                           "Run with a display (or under Xvfb) for the 3D view; "
                           "everything else works.")
            label.setAlignment(Qt.AlignmentFlag.AlignCenter)
            label.setWordWrap(True)
            label.setStyleSheet("color: #555; background: #eee; border: 1px solid #ccc;")
            self.label = label
            layout.addWidget(label)
        self.setMinimumSize(320, 260)

    def _build_scene(self) -> None:
        import pyqtgraph.opengl as gl
        from pyqtgraph import Vector
        from pyqtgraph.opengl.GLViewWidget import GLViewMixin
        from PySide6.QtOpenGL import QOpenGLWindow

        class SceneWindow(GLViewMixin, QOpenGLWindow):
            """pyqtgraph's GL view (items, camera, mouse) in a QOpenGLWindow."""

            def rect(self) -> QRect:  # what a QWidget has, for the text items' projection
                return QRect(0, 0, self.width(), self.height())

        view = SceneWindow()
        # A depth buffer, as a QOpenGLWidget's frame buffer has (a window's default format
        # may have none, and then nearer parts would not hide farther ones).
        surface = QSurfaceFormat(view.format())
        surface.setDepthBufferSize(24)
        view.setFormat(surface)
        view.setBackgroundColor((250, 251, 253))
        view.setCameraPosition(pos=Vector(0, 0, 0.95), distance=5.2, elevation=16, azimuth=-58)
        grid = gl.GLGridItem(color=(0, 0, 0, 45))
        grid.setSize(5, 5)
        grid.setSpacing(0.5, 0.5)
        view.addItem(grid)
        self._base = gl.GLMeshItem(color=(0.62, 0.64, 0.68, 1.0), smooth=False,
                                   glOptions="translucent")
        self._top = gl.GLMeshItem(color=(0.55, 0.68, 0.88, 0.75), smooth=False,
                                  glOptions="translucent")
        self._base_edge = gl.GLLinePlotItem(color=(0.25, 0.27, 0.3, 1), width=2, antialias=True)
        self._top_edge = gl.GLLinePlotItem(color=(0.12, 0.25, 0.5, 1), width=2, antialias=True)
        self._com = _ball(gl, 0.07, (1.0, 0.55, 0.0, 1.0))
        self._com_arm = gl.GLLinePlotItem(color=(1.0, 0.55, 0.0, 0.8), width=2, antialias=True)
        self._legs = gl.GLLinePlotItem(mode="lines", width=8, antialias=True)
        self._joints = [_ball(gl, 0.035, (0.2, 0.2, 0.25, 1.0)) for _ in range(12)]
        self._frames = gl.GLLinePlotItem(mode="lines", width=3, antialias=True)
        for item in (self._base, self._base_edge, self._top, self._top_edge, self._com,
                     self._com_arm, self._legs, *self._joints, self._frames):
            view.addItem(item)
        font = QFont()
        font.setPointSize(10)
        font.setBold(True)
        self._numbers = []
        for leg in range(6):
            text = gl.GLTextItem(text=str(leg + 1), color=(30, 30, 40, 255), font=font)
            view.addItem(text)
            self._numbers.append(text)
        self.scene = view
        self.gl = QWidget.createWindowContainer(view, self)
        self.gl.setFocusPolicy(Qt.FocusPolicy.ClickFocus)

    def show_state(self, platform: Platform, pose: np.ndarray, usage: np.ndarray) -> None:
        """Draw ``platform`` at absolute ``pose`` (6,), legs coloured by ``usage`` (6,)."""
        if self.gl is None:
            return
        legs = leg_geometry(platform, pose)
        base = platform.base_joints
        top = pose[:3] + legs.arms
        colours = np.repeat(usage_colours(usage), 2, axis=0)
        com = pose[:3] + legs.rotation @ platform.payload_com
        # The joints, the legs' colours and the centre of mass decide the whole picture: an
        # edit that leaves them (most edits, at most times) needs no new (software) GL frame.
        drawn = (np.ascontiguousarray(base).tobytes(), top.tobytes(), colours.tobytes(),
                 com.tobytes())
        if drawn == self._drawn:
            return
        self._drawn = drawn
        for mesh, edge, points in ((self._base, self._base_edge, base),
                                   (self._top, self._top_edge, top)):
            ring = _outline(points)
            vertices, faces = _fan(ring)
            mesh.setMeshData(vertexes=vertices, faces=faces)
            edge.setData(pos=np.vstack([ring, ring[:1]]))
        segments = np.stack([base, top], axis=1).reshape(12, 3)
        self._legs.setData(pos=segments, color=colours)
        for ball, position in zip(self._joints, np.vstack([base, top]), strict=True):
            _place(ball, position)
        for text, position in zip(self._numbers, 0.45 * base + 0.55 * top, strict=True):
            text.setData(pos=position + np.array([0.0, 0.0, 0.05]))
        _place(self._com, com)
        self._com_arm.setData(pos=np.vstack([pose[:3], com]))
        scale = max(float(np.max(np.linalg.norm(base[:, :2], axis=1))), 0.5)
        base_frame, base_colours = frame_lines(np.zeros(3), np.eye(3), 0.45 * scale)
        top_frame, top_colours = frame_lines(pose[:3], legs.rotation, 0.35 * scale)
        self._frames.setData(pos=np.vstack([base_frame, top_frame]),
                             color=np.vstack([base_colours, top_colours]))

    def render_image(self) -> QImage | None:
        """The 3D picture as it is drawn now (``None`` without OpenGL)."""
        if self.gl is None:
            return None
        return self.scene.grabFramebuffer()
