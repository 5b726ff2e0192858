"""hexamodel_gui: the desktop GUI of hexamodel (PySide6 + pyqtgraph over the numpy core).

Start it with ``hexamodel gui`` or :func:`hexamodel_gui.app.run`. The pieces:

- :mod:`.session`: the model/controller, holding the platform, the trajectory, the
  simulation result and the current time; every number comes from :mod:`hexamodel`;
- :mod:`.playback`: the play/pause/speed/loop clock (a ``QTimer``);
- :mod:`.sources`: the built-in trajectories and CSV files the session can load, and
  aircraft motion (flight CSV, JSBSim) cued by the core's :class:`hexamodel.MotionCueing`;
- :mod:`.jobs`: long computations on a worker thread, with progress and cancel
  (:mod:`.flights` flies JSBSim with it, :mod:`.mpc_runner` runs the MPC cueing);
- :mod:`.tuned`: the tuned classical washout the Motion cues tab scores (shipped as
  ``data/tuned_washout.toml``, or opened from a ``hexamodel tune`` folder);
- widget modules (:mod:`.parameter_panel`, :mod:`.view3d`, :mod:`.plots`, :mod:`.cue_plots`,
  :mod:`.transport`, :mod:`.analysis`) composed by :mod:`.window`.
"""

__all__ = ["run"]


def run(*args, **kwargs):
    """Start the GUI (see :func:`hexamodel_gui.app.run`)."""
    from .app import run as _run

    return _run(*args, **kwargs)
