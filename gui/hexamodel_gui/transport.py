"""The transport bar: trajectory choice, play/pause, timeline, speed and loop."""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSlider,
    QStyle,
    QWidget,
)

from . import sources
from .playback import SPEEDS, Playback
from .session import Session


class TransportBar(QWidget):
    """Controls of the session's time and trajectory.

    ``csvRequested()`` asks the window to open a trajectory file (a dialog).
    ``builtinRequested(str)`` asks for a built-in trajectory by name.
    """

    csvRequested = Signal()
    builtinRequested = Signal(str)

    def __init__(self, session: Session, playback: Playback, parent=None) -> None:
        super().__init__(parent)
        self._session = session
        self._playback = playback
        self.trajectories = QComboBox()
        self.trajectories.addItems(sources.builtin_names())
        self.trajectories.setToolTip("built-in trajectory")
        self.trajectories.setMinimumContentsLength(16)
        self.load_csv = QPushButton("CSV…")
        self.load_csv.setToolTip("load a trajectory CSV (t, x, y, z, roll, pitch, yaw)")
        self.aircraft = QPushButton("Aircraft…")
        self.aircraft.setToolTip("aircraft motion through the washout: a flight CSV "
                                 "(t, f_x, f_y, f_z, p, q, r) or a JSBSim flight")
        self.play = QPushButton()
        self.play.setToolTip("play / pause (space)")
        self.play.setShortcut(Qt.Key.Key_Space)
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setToolTip("scrub along the trajectory")
        self.time_label = QLabel()
        self.time_label.setMinimumWidth(120)
        self.speed = QComboBox()
        for speed in SPEEDS:
            self.speed.addItem(f"×{speed:g}", speed)
        self.speed.setCurrentIndex(SPEEDS.index(1.0))
        self.speed.setToolTip("playback speed")
        self.loop = QCheckBox("loop")
        self.loop.setChecked(playback.loop)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(6, 2, 6, 2)
        for widget in (QLabel("Trajectory:"), self.trajectories, self.load_csv, self.aircraft,
                       self.play):
            layout.addWidget(widget)
        layout.addWidget(self.slider, stretch=1)
        for widget in (self.time_label, self.speed, self.loop):
            layout.addWidget(widget)

        self.trajectories.activated.connect(
            lambda index: self.builtinRequested.emit(self.trajectories.itemText(index)))
        self.load_csv.clicked.connect(self.csvRequested)
        self.play.clicked.connect(playback.toggle)
        self.slider.valueChanged.connect(session.set_index)
        self.speed.currentIndexChanged.connect(
            lambda index: playback.set_speed(self.speed.itemData(index)))
        self.loop.toggled.connect(lambda on: setattr(playback, "loop", on))
        playback.playingChanged.connect(self._show_playing)
        session.timeChanged.connect(self._show_time)
        # Bound methods, not lambdas, on the session's signals: PySide holds a lambda strongly,
        # and one capturing self would keep this widget's Python side alive with the session.
        session.resultChanged.connect(self._show_result)
        self._show_trajectory()
        self._show_playing(False)

    def _show_result(self, result) -> None:
        self._show_trajectory()

    def _show_trajectory(self) -> None:
        trajectory = self._session.trajectory
        self.slider.blockSignals(True)
        self.slider.setRange(0, len(trajectory) - 1)
        self.slider.blockSignals(False)
        label = self._session.source.label
        index = self.trajectories.findText(label)
        if index < 0:
            self.trajectories.addItem(label)
            index = self.trajectories.count() - 1
        self.trajectories.setCurrentIndex(index)
        self._show_time(self._session.index)

    def _show_playing(self, playing: bool) -> None:
        icon = QStyle.StandardPixmap.SP_MediaPause if playing else \
            QStyle.StandardPixmap.SP_MediaPlay
        self.play.setIcon(self.style().standardIcon(icon))
        self.play.setText("Pause" if playing else "Play")

    def _show_time(self, index: int) -> None:
        self.slider.blockSignals(True)
        self.slider.setValue(index)
        self.slider.blockSignals(False)
        trajectory = self._session.trajectory
        self.time_label.setText(f"{trajectory.time[index]:7.2f} / {trajectory.time[-1]:.2f} s")
