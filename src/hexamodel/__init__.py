"""hexamodel: kinematics, dynamics and motion cueing of Stewart-Gough motion platforms.

Poses are ``[x, y, z, roll, pitch, yaw]`` in the base frame (Z up, X forward, Y left; metres,
radians; ZYX Euler angles), arrays of shape ``(..., 6)``; see the docs' Conventions page.
"""

import importlib

#: Each public name and the module that defines it. A name is imported when first used (PEP
#: 562's module ``__getattr__``), so ``import hexamodel`` imports nothing (numpy included)
#: until then, and a program (the command line, an FMU's slave, a Dask worker) imports the
#: parts it uses.
_ORIGINS = {
    "DEFAULT_MANOEUVRE": ".trajectories.manoeuvres",
    "MANOEUVRES": ".trajectories.manoeuvres",
    "PARAMETERS": ".model.platform",
    "Actuator": ".model.parts",
    "AircraftMotion": ".cueing.aircraft",
    "ConvergenceError": ".errors",
    "CueingResult": ".cueing.pipeline",
    "Drive": ".model.drive",
    "Envelope": ".analysis.envelope",
    "ForwardKinematicsResult": ".kinematics.forward",
    "JointGeometry": ".model.geometry",
    "JointLimits": ".model.parts",
    "Legs": ".model.parts",
    "MotionCueing": ".cueing.pipeline",
    "Payload": ".model.parts",
    "Platform": ".model.platform",
    "SeedGeometry": ".model.geometry",
    "SimulationResult": ".analysis.simulation",
    "SimulationSummary": ".analysis.summary",
    "Trajectory": ".trajectories.trajectory",
    "WashoutFilter": ".cueing.washout",
    "WashoutOutput": ".cueing.washout",
    "WashoutParameters": ".model.washout_parameters",
    "Workspace": ".analysis.workspace",
    "body_to_platform": ".cueing.aircraft",
    "constant_orientation_workspace": ".analysis.workspace",
    "list_manoeuvres": ".trajectories.manoeuvres",
    "load_trajectory": ".io.trajectory_files",
    "manoeuvre": ".trajectories.manoeuvres",
    "motion_envelope": ".analysis.envelope",
    "orientation_workspace": ".analysis.workspace",
    "read_trajectory": ".io.trajectory_files",
    "simulate": ".analysis.simulation",
    "write_trajectory": ".io.trajectory_files",
}
#: The sub-packages an attribute imports (``hexamodel.analysis`` after ``import hexamodel``).
_SUBPACKAGES = frozenset({"analysis", "cli", "constants", "cueing", "dynamics", "errors", "fmi",
                          "io", "kinematics", "model", "plotting", "step", "trajectories"})

__all__ = list(_ORIGINS)


def __getattr__(name: str) -> object:
    if name in _ORIGINS:
        value = getattr(importlib.import_module(_ORIGINS[name], __name__), name)
    elif name in _SUBPACKAGES:
        value = importlib.import_module(f".{name}", __name__)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # looked up once
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


__version__ = "0.1.0"
