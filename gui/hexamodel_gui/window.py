"""The main window: composes the panels over one :class:`Session` and one :class:`Playback`.

The window owns the menus and the file dialogs; what a menu entry does is a method taking a
path (``open_config(path)``, ``load_csv(path)``, …) so that scripts and tests call it directly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PySide6.QtCore import QPoint, QRect, Qt
from PySide6.QtGui import QAction, QKeySequence, QPainter, QPixmap
from PySide6.QtWidgets import (
    QDialog,
    QDockWidget,
    QFileDialog,
    QLabel,
    QMainWindow,
    QMenu,
    QMessageBox,
    QSplitter,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

from hexamodel.cueing.pipeline import cue

from . import reports, sources, tuned
from .analysis import TablePanel, WorkspacePanel
from .cue_plots import CLASSICAL, TUNED, CuePanel
from .design_view import DesignPanel, read_design_folder
from .flights import FlightDialog, FlightRunner, ah1s_flights, jsbsim_missing
from .lazy import WhenShown
from .mpc_runner import compiler_found, describe, gui_parameters, mpc_missing
from .omct_panel import OmctPanel
from .parameter_panel import ParameterPanel
from .playback import Playback
from .plots import PlotPanel
from .session import Session
from .transport import TransportBar
from .view3d import PlatformView


class MainWindow(QMainWindow):
    """hexamodel's desktop window."""

    def __init__(self, session: Session | None = None, parent=None) -> None:
        super().__init__(parent)
        self.session = Session() if session is None else session
        self.playback = Playback(self.session, self)
        self.last_error = ""
        self._kept_tab: str | None = None
        self._usage = np.zeros((1, 6))
        #: The tuned classical washout scored beside the others (:mod:`hexamodel_gui.tuned`).
        self.tuned = tuned.shipped()
        self._tuned_cueing: tuple[tuple, object] | None = None  # (key, cueing or error)
        #: Whether the MPC is compiled (a C compiler is here) or run on CasADi's VM.
        self.mpc_compiled = compiler_found()
        #: The MPC's other parameters (``hexamodel gui --mpc FILE.toml``); None: the defaults.
        self.mpc_base = None
        self.setWindowTitle("hexamodel: Stewart-Gough motion platform")

        self.parameters = ParameterPanel(self.session)
        self.view = PlatformView()
        self.plots = PlotPanel()
        self.cues = CuePanel()
        self.right = QTabWidget()
        self.right.addTab(self.plots, "Legs and pose")
        self.right.addTab(self.cues, "Motion cues")
        self.omct = OmctPanel()
        self.right.addTab(self.omct, "OMCT")
        self.design = DesignPanel()
        self.right.addTab(self.design, "Design")
        self.flight = FlightRunner()
        self.transport = TransportBar(self.session, self.playback)
        self.summary = TablePanel()
        self.drive = TablePanel()  # the drives' sizing, shown with a [drive] table
        self.drive.hide()
        summary_tab = QSplitter(Qt.Orientation.Vertical)
        summary_tab.addWidget(self.summary)
        summary_tab.addWidget(self.drive)
        self.envelope = TablePanel(fit_contents=True)
        self.workspace = WorkspacePanel()
        self.analysis = QTabWidget()
        self.analysis.addTab(summary_tab, "Trajectory summary")
        self.analysis.addTab(self.envelope, "Motion envelope")
        self.analysis.addTab(self.workspace, "Workspace slice")
        self._envelope_of = None  # the platform whose envelope the table shows
        self.analysis.currentChanged.connect(lambda _index: self._show_envelope())
        # The plots, the cues and the summary are brought up to date when they can be seen:
        # an edit updates the tabs in front; a tab brought forward later is updated then,
        # once (lazy.py). Reading their contents brings them up to date first.
        self._plots_shown = WhenShown(self.plots, self._show_plots)
        self._cues_shown = WhenShown(self.cues, self._show_cues)
        self._summary_shown = WhenShown(summary_tab, self._show_summary)
        self.plots.before_reading = self._plots_shown.current
        self.cues.before_reading = self._cues_shown.current
        self._lay_out()
        self._make_menus()

        session = self.session
        session.resultChanged.connect(self._show_result)
        session.timeChanged.connect(self._show_time)
        session.platformChanged.connect(self._show_platform)
        session.washoutChanged.connect(self._show_washout)
        self.plots.timeRequested.connect(session.set_time)
        self.cues.timeRequested.connect(session.set_time)
        self.cues.algorithm.currentIndexChanged.connect(self._algorithm_changed)
        self.cues.mpcModeChanged.connect(lambda: self._algorithm_changed(0))
        self.cues.tunedRequested.connect(self._ask_tuned)
        self.cues.mpc.computed.connect(self._mpc_computed)
        self.cues.mpc.failed.connect(self._mpc_failed)
        self.transport.builtinRequested.connect(self.load_builtin)
        self.transport.csvRequested.connect(self._ask_csv)
        self.transport.aircraft.setMenu(self.aircraft_menu)
        self.design.designChosen.connect(self._design_chosen)
        self.design.openRequested.connect(self._ask_design_result)
        self.flight.flown.connect(self._flown)
        self.flight.failed.connect(lambda message: self.show_error("Cannot fly JSBSim",
                                                                   message))
        self._show_platform(session.platform)
        self._show_result(session.result)
        # The tabs in front at the start are filled now, before the window is first laid out
        # and shown, as they always were (pyqtgraph's peak downsampling then draws the curves
        # exactly as before; filled at the show, a few pixels differ).
        self._plots_shown.current()
        self._summary_shown.current()

    # -- layout ------------------------------------------------------------------------------

    def _lay_out(self) -> None:
        dock = QDockWidget("Platform parameters", self)
        dock.setObjectName("parameters")
        dock.setWidget(self.parameters)
        dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                         | QDockWidget.DockWidgetFeature.DockWidgetFloatable)
        self.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, dock)
        self.resizeDocks([dock], [400], Qt.Orientation.Horizontal)
        left = QSplitter(Qt.Orientation.Vertical)
        left.addWidget(self.view)
        left.addWidget(self.analysis)
        left.setSizes([660, 290])
        main = QSplitter(Qt.Orientation.Horizontal)
        main.addWidget(left)
        main.addWidget(self.right)
        main.setSizes([560, 740])
        central = QWidget()
        layout = QVBoxLayout(central)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.addWidget(main, stretch=1)
        layout.addWidget(self.transport)
        self.setCentralWidget(central)
        self.status = QLabel()
        self.statusBar().addWidget(self.status, 1)
        self.statusBar().addPermanentWidget(self.flight)
        self.resize(1600, 1000)

    def _make_menus(self) -> None:
        def action(menu, text, slot, shortcut=None):
            item = QAction(text, self)
            if shortcut is not None:
                item.setShortcut(shortcut)
            item.triggered.connect(slot)
            menu.addAction(item)
            return item

        platform = self.menuBar().addMenu("&Platform")
        action(platform, "&Open configuration…", self._ask_open_config, QKeySequence.Open)
        action(platform, "&Save configuration…", self._ask_save_config, QKeySequence.Save)
        action(platform, "&Reset to default", self.reset_platform)
        action(platform, "Open &tuned washout…", self._ask_tuned)
        platform.addSeparator()
        action(platform, "&Quit", self.close, QKeySequence.Quit)
        trajectory = self.menuBar().addMenu("&Trajectory")
        action(trajectory, "Load &CSV…", self._ask_csv)
        self.aircraft_menu = QMenu("&Aircraft motion (washout)", self)
        action(self.aircraft_menu, "Flight &CSV (t, f_x, f_y, f_z, p, q, r)…",
               self._ask_aircraft_csv)
        action(self.aircraft_menu, "Fly &JSBSim…", self._ask_jsbsim)
        for label, script, variant in ah1s_flights():
            action(self.aircraft_menu, f"{label}, 60 s",
                   lambda _=False, s=script, v=variant: self.fly_jsbsim(s, v))
        trajectory.addMenu(self.aircraft_menu)
        action(trajectory, "Play / pause", self.playback.toggle)
        design = self.menuBar().addMenu("&Design")
        action(design, "Open design &result…", self._ask_design_result)
        export = self.menuBar().addMenu("&Export")
        action(export, "Results as &CSV…", self._ask_export_results)
        action(export, "Plots as &PNG…", self._ask_export_plots)
        action(export, "&Window as PNG…", self._ask_screenshot)

    # -- showing the session -----------------------------------------------------------------

    def _show_platform(self, platform) -> None:
        self._show_envelope()
        self.workspace.set_platform(platform)
        self.omct.set_configuration(platform, self.session.washout)

    def _show_envelope(self) -> None:
        """The motion envelope of the session's platform, computed only while its tab is
        shown (some 15 ms a platform: not on every edit made with the tab hidden)."""
        platform = self.session.platform
        if self.analysis.currentWidget() is not self.envelope or self._envelope_of is platform:
            return
        try:
            table = reports.envelope_table(platform)
        except ValueError as error:  # the core finds no envelope for this platform
            table = reports.Table([], [], f"No motion envelope: {error}.", ok=False)
        self.envelope.show_table(table)
        self._envelope_of = platform

    def _show_washout(self, washout) -> None:
        self.omct.set_configuration(self.session.platform, washout)

    def _show_result(self, result) -> None:
        self._usage = result.limit_usage
        self._plots_shown.changed()
        self._cues_changed()
        self._summary_shown.changed()
        self._show_time(self.session.index)

    def _show_plots(self) -> None:
        self.plots.show_result(self.session.platform, self.session.result)

    def _show_summary(self) -> None:
        summary, drive = reports.summary_tables(self.session.platform, self.session.result)
        self.summary.show_table(summary)
        if drive is not None:
            self.drive.show_table(drive)
        self.drive.setVisible(drive is not None)

    def current_tables(self) -> None:
        """Bring the trajectory summary (and the drives' table) up to date if their tab is
        hidden (they are shown when it is brought forward): for code that reads them."""
        self._summary_shown.current()

    @property
    def mpc_parameters(self):
        """The ``MpcParameters`` the MPC runs with: :attr:`mpc_base` with the tab's
        prediction and tracking (see :func:`hexamodel_gui.mpc_runner.gui_parameters`)."""
        return gui_parameters(*self.cues.mpc_mode, compiled=self.mpc_compiled,
                              base=self.mpc_base)

    def tuned_cueing(self):
        """The tuned classical washout's cueing of the current flight on the current platform
        (with the platform washout's pilot station and stroke margin), computed once for
        them; None without an aircraft motion. ``ValueError`` if the core refuses it."""
        session = self.session
        motion = session.aircraft
        if motion is None:
            return None
        washout = self.tuned.on(session.washout)
        key = (motion, session.platform, washout)
        known = self._tuned_cueing
        if known is None or known[0][0] is not motion or known[0][1] is not session.platform \
                or known[0][2] != washout:
            try:
                known = (key, cue(session.platform, motion, washout))
            except ValueError as error:
                known = (key, error)
            self._tuned_cueing = known
        if isinstance(known[1], ValueError):
            raise known[1]
        return known[1]

    def _cues_changed(self) -> None:
        """The flight, the configuration, the algorithm or the tuned set changed: ask for
        the MPC's cueing if it is played and not computed (even with the tab hidden: it is
        what the platform plays), and show the cues when the tab is seen."""
        session, motion = self.session, self.session.aircraft
        if motion is not None and self.cues.algorithm_key == "mpc":
            runner, mpc = self.cues.mpc, self.mpc_parameters
            if runner.result_for(motion, session.platform, session.washout, mpc) is None:
                runner.request(motion, session.platform, session.washout, mpc)
        self._cues_shown.changed()

    def _show_cues(self) -> None:
        session = self.session
        motion, classical = session.aircraft, session.classical_cueing
        compare = {CLASSICAL: classical}
        problem = ""
        try:
            tuned_result = self.tuned_cueing()
        except ValueError as error:
            tuned_result, problem = None, str(error)
        if motion is not None and not problem:
            compare[TUNED] = tuned_result
        self.cues.show_tuned(self.tuned.label, self.tuned.description,
                             self.tuned.differences(session.platform), problem)
        playing = "classical washout"
        if motion is not None:
            runner, mpc = self.cues.mpc, self.mpc_parameters
            result = runner.result_for(motion, session.platform, session.washout, mpc)
            if self.cues.algorithm_key == "mpc":
                if result is None:  # (asked for by _cues_changed)
                    playing = "classical washout (the MPC is being computed)"
                elif session.cueing is result:
                    playing = describe(mpc)
            if result is not None or self.cues.algorithm_key == "mpc":
                compare[describe(mpc)] = result
        self.cues.show_cueing(motion, session.cueing, session.platform.gravity, compare,
                              playing)

    def _algorithm_changed(self, _index: int) -> None:
        """Play what the tab chooses: the classical washout, or the MPC in its mode (its
        result if there is one for the configuration, else the classical washout until it
        is computed)."""
        session = self.session
        motion = session.aircraft
        wanted = None  # the classical washout's cueing
        if self.cues.algorithm_key == "mpc":
            reason = mpc_missing()
            if reason is not None:
                self.cues.algorithm.setCurrentIndex(0)
                self.show_error("Cannot cue with the MPC", reason)
                return
            if motion is not None:
                wanted = self.cues.mpc.result_for(motion, session.platform, session.washout,
                                                  self.mpc_parameters)
        else:
            self.cues.mpc.stop()
        if motion is not None and session.cueing is not (wanted or session.classical_cueing):
            session.use_cueing(wanted)  # resultChanged: shows the cues (and asks for the MPC)
            return
        self._cues_changed()

    def _mpc_computed(self, result) -> None:
        """The MPC's cueing of the current flight, configuration and mode: play it."""
        session = self.session
        if (self.cues.algorithm_key == "mpc" and session.aircraft is not None
                and self.cues.mpc.result_for(session.aircraft, session.platform,
                                             session.washout, self.mpc_parameters) is result):
            self._try("Cannot play the MPC's cueing", lambda: session.use_cueing(result),
                      "playing the MPC's cueing")

    def open_tuned_washout(self, path: str | Path) -> bool:
        """Score the tuned washout of a ``hexamodel tune --out`` folder (or its
        ``tuned.toml``) or of a platform TOML's ``[washout]`` instead of the one before."""
        try:
            chosen = tuned.read_tuned(path)
        except (ValueError, OSError) as error:
            self.show_error("Cannot open the tuned washout", str(error))
            return False
        self.tuned, self._tuned_cueing = chosen, None
        self.last_error = ""
        self.status.setText(f"tuned washout: {chosen.label}")
        self._cues_changed()
        return True

    def _mpc_failed(self, message: str) -> None:
        self.show_error("The MPC failed", message)

    @property
    def mpc_pending(self) -> bool:
        """True while the MPC cueing is being computed (or about to be)."""
        return self.cues.mpc.pending

    def _show_time(self, index: int) -> None:
        session = self.session
        self.view.show_state(session.platform, session.pose, self._usage[index])
        self.plots.show_time(session.time)
        self.cues.show_time(session.time)

    @property
    def usage_history(self) -> np.ndarray:
        """Limit usage of each leg at every sample, shape (T, 6)."""
        return self._usage

    @property
    def usage(self) -> np.ndarray:
        """Limit usage of each leg at the current sample, shape (6,) (see
        :attr:`hexamodel.SimulationResult.limit_usage`)."""
        return self._usage[self.session.index]

    # -- what the menus do -------------------------------------------------------------------

    def show_error(self, title: str, message: str) -> None:
        """Say what went wrong, in the status bar and a (non-blocking) message box."""
        self.last_error = message
        self.status.setText(f"{title}: {message}")
        box = QMessageBox(QMessageBox.Icon.Warning, title, message, QMessageBox.StandardButton.Ok,
                          self)
        box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        box.open()

    def _try(self, title: str, work, done: str = "") -> bool:
        try:
            work()
        except (ValueError, OSError) as error:
            self.show_error(title, str(error))
            return False
        self.last_error = ""
        self.status.setText(done)
        return True

    def open_config(self, path: str | Path) -> bool:
        return self._try("Cannot open the configuration",
                         lambda: self.session.load_platform(path), f"opened {path}")

    def save_config(self, path: str | Path) -> bool:
        return self._try("Cannot save the configuration",
                         lambda: self.session.save_platform(path), f"saved {path}")

    def reset_platform(self) -> None:
        self.session.reset_platform()
        self.status.setText("platform reset to the default")

    def load_builtin(self, name: str) -> bool:
        if name not in sources.builtin_names():
            return name == self.session.source.label  # a loaded CSV chosen again
        return self._try("Cannot load the trajectory", lambda: self.session.load_builtin(name),
                         f"trajectory: {name}")

    def load_csv(self, path: str | Path) -> bool:
        return self._try("Cannot load the trajectory", lambda: self.session.load_csv(path),
                         f"trajectory: {path}")

    def load_aircraft_csv(self, path: str | Path) -> bool:
        """Cue a flight CSV through the washout (and show the cues)."""
        ok = self._try("Cannot load the aircraft motion",
                       lambda: self.session.load_aircraft_csv(path), f"aircraft motion: {path}")
        if ok:
            self._show_cueing_tabs()
        return ok

    def fly_jsbsim(self, script: str, variant: int | None = None,
                   duration: float = 60.0) -> bool:
        """Start flying a JSBSim script on a worker; the session cues it when it is done."""
        reason = jsbsim_missing()
        if reason is not None:
            self.show_error("Cannot fly JSBSim", reason)
            return False
        self.flight.fly(script, variant, duration)
        return True

    @property
    def flight_pending(self) -> bool:
        """True while a JSBSim flight is being flown."""
        return self.flight.pending

    def _flown(self, source) -> None:
        if self._try("Cannot cue the flight", lambda: self.session.set_source(source),
                     f"aircraft motion: {source.label}"):
            self._show_cueing_tabs()

    def tab_names(self) -> list[str]:
        """The titles of the tabs :meth:`show_tab` can show (right side, then analysis)."""
        return [tabs.tabText(i) for tabs in (self.right, self.analysis)
                for i in range(tabs.count())]

    def show_tab(self, name: str, keep: bool = False) -> None:
        """Bring the tab titled ``name`` (case-insensitive; a unique start of it is enough) to
        the front; ``ValueError`` names the tabs if none or several match. With ``keep``, the
        JSBSim flight being flown shows it again when it is cued (instead of the cues)."""
        wanted = name.strip().lower()
        found = [(tabs, i) for tabs in (self.right, self.analysis) for i in range(tabs.count())
                 if tabs.tabText(i).lower() == wanted]
        if not found:
            found = [(tabs, i) for tabs in (self.right, self.analysis)
                     for i in range(tabs.count()) if tabs.tabText(i).lower().startswith(wanted)]
        if len(found) != 1:
            raise ValueError(f"--tab: {'no' if not found else 'more than one'} tab {name!r}; "
                             f"tabs: {', '.join(self.tab_names())}")
        tabs, index = found[0]
        tabs.setCurrentIndex(index)
        self._kept_tab = name if keep else None

    def _show_cueing_tabs(self) -> None:
        kept, self._kept_tab = self._kept_tab, None
        if kept is not None:
            self.show_tab(kept)
        else:
            self.right.setCurrentWidget(self.cues)
        self.parameters.show_group("washout")

    def open_design_result(self, folder: str | Path) -> bool:
        """Show the Pareto front of a ``hexamodel design --out`` folder in the *Design* tab
        (brought to the front); clicking a design opens its TOML as :meth:`open_config`
        does."""
        try:
            design = read_design_folder(folder)
        except (ValueError, OSError) as error:
            self.show_error("Cannot open the design result", str(error))
            return False
        self.design.show_design(design)
        self.right.setCurrentWidget(self.design)
        self.last_error = ""
        self.status.setText(f"design result: {folder} ({len(design.files)} Pareto designs)")
        return True

    def _design_chosen(self, path) -> None:
        self.open_config(path)

    def export_results(self, path: str | Path) -> bool:
        return self._try("Cannot export the results",
                         lambda: self.session.export_results(path), f"results written to {path}")

    def export_plots(self, path: str | Path) -> bool:
        return self._try("Cannot export the plots",
                         lambda: save_image(self.plots.render_image(), path),
                         f"plots written to {path}")

    def grab_window(self) -> QPixmap:
        """The whole window as a picture, with the 3D view's OpenGL frame drawn in."""
        picture = self.grab()
        frame = self.view.render_image()
        if frame is not None and not frame.isNull():
            gl = self.view.gl
            painter = QPainter(picture)
            painter.drawImage(QRect(gl.mapTo(self, QPoint(0, 0)), gl.size()), frame)
            painter.end()
        return picture

    def save_screenshot(self, path: str | Path) -> bool:
        return self._try("Cannot save the screenshot",
                         lambda: save_image(self.grab_window(), path),
                         f"window saved to {path}")

    # -- dialogs -----------------------------------------------------------------------------

    def _ask(self, save: bool, title: str, filter_: str) -> str:
        ask = QFileDialog.getSaveFileName if save else QFileDialog.getOpenFileName
        path, _ = ask(self, title, "", filter_)
        return path

    def _ask_open_config(self) -> None:
        if path := self._ask(False, "Open configuration", "TOML (*.toml);;All files (*)"):
            self.open_config(path)

    def _ask_save_config(self) -> None:
        if path := self._ask(True, "Save configuration", "TOML (*.toml)"):
            self.save_config(path)

    def _ask_csv(self) -> None:
        if path := self._ask(False, "Load trajectory", "CSV (*.csv);;All files (*)"):
            self.load_csv(path)

    def _ask_aircraft_csv(self) -> None:
        if path := self._ask(False, "Load aircraft motion", "CSV (*.csv);;All files (*)"):
            self.load_aircraft_csv(path)

    def _ask_jsbsim(self) -> None:
        dialog = FlightDialog(self)
        if dialog.exec() == QDialog.DialogCode.Accepted:
            self.fly_jsbsim(*dialog.choice())

    def _ask_tuned(self) -> None:
        path = self._ask(False, "Open tuned washout (a 'hexamodel tune --out' folder's "
                         "tuned.toml, or a platform TOML)", "TOML (*.toml);;All files (*)")
        if path:
            self.open_tuned_washout(path)

    def _ask_design_result(self) -> None:
        folder = QFileDialog.getExistingDirectory(self, "Open design result (hexamodel design "
                                                  "--out folder)")
        if folder:
            self.open_design_result(folder)

    def _ask_export_results(self) -> None:
        if path := self._ask(True, "Export results", "CSV (*.csv)"):
            self.export_results(path)

    def _ask_export_plots(self) -> None:
        if path := self._ask(True, "Export plots", "PNG (*.png)"):
            self.export_plots(path)

    def _ask_screenshot(self) -> None:
        if path := self._ask(True, "Save window", "PNG (*.png)"):
            self.save_screenshot(path)

    def closeEvent(self, event) -> None:  # noqa: N802 - Qt's name
        self.playback.pause()
        self.workspace.stop()
        self.omct.stop()
        self.cues.mpc.stop()
        self.flight.stop()
        for box in self.findChildren(QMessageBox):
            box.close()
        super().closeEvent(event)


def save_image(image, path) -> None:
    """Save a ``QImage``/``QPixmap``; ``OSError`` if Qt cannot write it."""
    if not image.save(str(path)):
        raise OSError(f"could not write the image {path}")
