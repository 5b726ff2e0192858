"""The C step library (hexamodel/step/csrc) against the numpy core and the pythonfmu slave,
through the production bindings (hexamodel.step.compiled).

Tolerance: 1e-9 relative to the largest magnitude of each compared quantity (per series and
field) unless a test says otherwise.
"""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmu_support import ROOT, require_compiler, skip_or_fail

from hexamodel import PARAMETERS, MotionCueing, Platform, WashoutParameters
from hexamodel.cueing.cues import pilot_cues
from hexamodel.cueing.discretisation import expm
from hexamodel.cueing.safety import limit_command
from hexamodel.cueing.washout import WashoutFilter
from hexamodel.model.washout_parameters import WASHOUT_PARAMETERS
from hexamodel.step import compiled, native
from hexamodel.step.estimation import PoseDerivativeEstimator, derivative_weights
from hexamodel.step.python_kernel import StepModel

TOLERANCE = 1e-9
PLATFORM_NAMES = [info.name for info in PARAMETERS]
WASHOUT_NAMES = [info.name for info in WASHOUT_PARAMETERS]
BISECTION_STEP = 2.0 ** -24
WARNINGS = ("-Wall", "-Wextra", "-Wpedantic", "-Wshadow", "-Werror")


@pytest.fixture(scope="module")
def kernel(step_library):
    return native.load_kernel(step_library)


class Library:
    """The production bindings, with the few test helpers the library exports."""

    def __init__(self, kernel) -> None:
        self.kernel = kernel
        self.functions = compiled.library(kernel)

    def cueing(self, platform_values, washout_values):
        return Cueing(platform_values, washout_values, self.kernel)

    def model(self):
        return Model(self.kernel)

    def estimator(self):
        return compiled.CompiledEstimator(self.kernel)

    def expm(self, matrix):
        matrix = np.ascontiguousarray(matrix, dtype=float)
        out = np.empty_like(matrix)
        self.functions.expm(matrix.shape[0], matrix.ctypes.data, out.ctypes.data)
        return out

    def derivative_weights(self, offsets, degree):
        offsets = np.ascontiguousarray(offsets, dtype=float)
        weights = np.zeros((2, 6))
        self.functions.derivative_weights(offsets.size, offsets.ctypes.data, degree,
                                          weights.ctypes.data)
        return weights[:, :offsets.size]

    def format_real(self, value):
        return self.functions.format_real(value)

    def defaults(self):
        return self.functions.defaults()


class Cueing(compiled.CompiledCueing):
    def run(self, force, rate, dt):
        return super().run(force, rate, dt)._asdict()

    def step(self, force, rate, dt):
        sample = super().step(force, rate, dt)
        return CueingSampleCopy(list(sample.demand), list(sample.command), sample.scale,
                                sample.limited, list(sample.cue))


class CueingSampleCopy:
    def __init__(self, demand, command, scale, limited, cue):
        self.demand, self.command, self.scale, self.limited, self.cue = (demand, command,
                                                                         scale, limited, cue)


class Model:
    """CompiledModel with the slave-comparison helpers: init/step return (status, message)."""

    def __init__(self, kernel) -> None:
        self.model = compiled.CompiledModel(kernel)
        self.outputs = self.model.outputs

    def init(self, platform_values, washout_values, input_mode=0, derivatives=False,
             pose_inputs=None, aircraft=None):
        self.set_inputs(pose_inputs, aircraft)
        ok, message = self.model.init(list(platform_values), list(washout_values), input_mode,
                                      derivatives)
        return (0 if ok else -1), message

    def set_inputs(self, pose_inputs=None, aircraft=None):
        if pose_inputs is not None:
            self.model.inputs.pose_inputs[:] = [float(v) for v in pose_inputs]
        if aircraft is not None:
            self.model.inputs.aircraft[:] = [float(v) for v in aircraft]

    def step(self, t, h, pose_inputs=None, aircraft=None):
        self.set_inputs(pose_inputs, aircraft)
        ok, message = self.model.step(t, h)
        return (0 if ok else -1), message

    def snapshot(self) -> bytes:
        return self.model.snapshot()

    def restore(self, state: bytes) -> None:
        self.model.restore(state)

    def output_vector(self):
        o = self.outputs
        return (list(o.legs), list(o.cueing), bool(o.limits_ok), o.violations, bool(o.limited))


class H:
    """The scratch harness's helpers, on the production functions."""

    CFLAGS = ("-O2",)
    platform_values = staticmethod(compiled.platform_values)
    washout_values = staticmethod(compiled.washout_values)

    @staticmethod
    def relative_error(got, expected):
        """max |got - expected| / max |expected| (0 if both are zero)."""
        got, expected = np.asarray(got, dtype=float), np.asarray(expected, dtype=float)
        scale = np.max(np.abs(expected)) if expected.size else 0.0
        difference = np.max(np.abs(got - expected)) if expected.size else 0.0
        return difference / scale if scale > 0 else difference


@pytest.fixture(scope="module")
def library(kernel):
    return Library(kernel)


@pytest.fixture(scope="module")
def flight():
    """(time, specific force, body rates) of an AH-1S flight (JSBSim), else a synthetic one."""
    try:
        import jsbsim  # noqa: F401
    except ImportError:
        return synthetic_flight(20000, 0.01) + ("synthetic multisine",)
    from hexamodel.io.jsbsim import fly

    run = fly("ah1s_flight_test", 200.0, 0.01)
    motion = run.motion
    return motion.time, motion.specific_force, motion.angular_rate, "JSBSim ah1s_flight_test"


def synthetic_flight(n, dt, seed=3, amplitude=1.0):
    """A multisine flight: specific force and body rates at a few incommensurate frequencies."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    frequencies = rng.uniform(0.05, 3.0, (6, 4))
    phases = rng.uniform(0, 2 * np.pi, (6, 4))
    scale = amplitude * np.array([3.0, 2.5, 2.0, 0.3, 0.25, 0.3])
    signal = np.stack([np.sin(np.outer(t, frequencies[k]) + phases[k]).sum(axis=1)
                       for k in range(6)], axis=1) * scale / 2
    signal[:, 2] -= 9.80665
    return t, signal[:, :3], signal[:, 3:]


def random_washout(rng) -> WashoutParameters:
    return WashoutParameters(
        gain_x=rng.uniform(0, 1.2), gain_y=rng.uniform(0, 1.2), gain_z=rng.uniform(0, 1.2),
        break_x=rng.uniform(0.5, 6), break_y=rng.uniform(0.5, 6), break_z=rng.uniform(0.5, 6),
        damping_x=rng.uniform(0.3, 2), damping_y=rng.uniform(0.3, 2),
        damping_z=rng.uniform(0.3, 2),
        return_x=rng.uniform(0.05, 2), return_y=rng.uniform(0.05, 2),
        return_z=rng.uniform(0.05, 2),
        gain_roll=rng.uniform(0, 1.2), gain_pitch=rng.uniform(0, 1.2),
        gain_yaw=rng.uniform(0, 1.2),
        break_roll=rng.uniform(0.2, 4), break_pitch=rng.uniform(0.2, 4),
        break_yaw=rng.uniform(0.2, 4),
        damping_roll=rng.uniform(0.3, 2), damping_pitch=rng.uniform(0.3, 2),
        damping_yaw=rng.uniform(0.3, 2),
        tilt_break=rng.uniform(0.5, 8), tilt_damping=rng.uniform(1, 3),
        tilt_rate_limit=rng.uniform(0.01, 0.5), tilt_limit=rng.uniform(0.02, 0.5),
        pilot_x=rng.uniform(-0.5, 0.5), pilot_y=rng.uniform(-0.5, 0.5),
        pilot_z=rng.uniform(0, 1.5), stroke_margin=rng.uniform(0, 0.05))


def compare_series(c, reference, tolerance=TOLERANCE, context=""):
    """C series (hexa_cueing_run's dict) against a CueingResult; returns the worst error.

    Samples whose safety-layer scale differs by one bisection step (a feasibility test at the
    stroke or speed limit decided differently by rounding) are compared with that step's
    tolerance and counted; every other sample to `tolerance`.
    """
    demand = np.hstack([reference.demand.pose, reference.demand.velocity,
                        reference.demand.acceleration])
    command = np.hstack([reference.pose, reference.velocity, reference.acceleration])
    cue = np.hstack([reference.cue_specific_force, reference.cue_angular_rate])
    worst = 0.0
    for block in range(3):
        for name, got, expected in (("demand", c["demand"], demand),):
            error = H.relative_error(got[:, 6 * block:6 * block + 6],
                                     expected[:, 6 * block:6 * block + 6])
            assert error <= tolerance, f"{context} {name} block {block}: {error}"
            worst = max(worst, error)
    borderline = np.abs(c["scale"] - reference.scale) > 1e-12
    assert np.all(np.abs(c["scale"] - reference.scale)[borderline] <= BISECTION_STEP * 1.0001), (
        f"{context}: scales differ by more than one bisection step")
    same = ~borderline
    for name, got, expected in (("command", c["command"], command), ("cue", c["cue"], cue)):
        for block in range(got.shape[1] // 3):
            columns = slice(3 * block, 3 * block + 3)
            error = H.relative_error(got[same][:, columns], expected[same][:, columns])
            assert error <= tolerance, f"{context} {name} columns {columns}: {error}"
            worst = max(worst, error)
            if borderline.any():
                near = H.relative_error(got[borderline][:, columns],
                                        expected[borderline][:, columns])
                assert near <= 2 * BISECTION_STEP, f"{context} {name} borderline: {near}"
    assert np.array_equal(c["limited"][same], reference.limited[same]), context
    return worst, int(borderline.sum())


# -- building blocks --------------------------------------------------------------------------

def test_numbers_print_as_python_repr(library):
    rng = np.random.default_rng(1)
    values = [0.0, -0.0, 1.0, 1500.0, 0.01, 1e-5, 1e-4, 1e15, 1e16, 1234567890123456.0,
              1.2345678901234568e17, 5e-324, 1.7976931348623157e308, 0.1 + 0.2, math.nan,
              math.inf, -math.inf, math.pi / 2]
    values += list(rng.normal(size=200) * 10.0 ** rng.integers(-12, 20, 200))
    for value in values:
        assert library.format_real(value) == repr(float(value))


def test_defaults_are_the_core_s(library):
    platform, washout = library.defaults()
    assert platform.tolist() == H.platform_values(Platform.default())
    assert washout.tolist() == H.washout_values(WashoutParameters())


def test_expm_is_the_core_s(library):
    rng = np.random.default_rng(2)
    for n in (2, 3, 4, 5):
        for scale in (1e-3, 0.1, 1.0, 10.0, 300.0):
            matrix = rng.normal(size=(n, n)) * scale
            assert H.relative_error(library.expm(matrix), expm(matrix)) <= 1e-12


def test_derivative_weights_are_the_core_s(library):
    rng = np.random.default_rng(3)
    for n in range(2, 7):
        for degree in range(1, min(3, n - 1) + 1):
            for _ in range(20):
                offsets = -np.concatenate([np.sort(rng.uniform(0, 0.05, n - 1))[::-1], [0.0]])
                got = library.derivative_weights(offsets, degree)
                expected = derivative_weights(offsets, degree)
                for row in range(2):
                    assert H.relative_error(got[row], expected[row]) <= 1e-11


@pytest.mark.parametrize("timing", ["uniform", "accumulated", "random", "repeats"])
def test_estimator_is_the_core_s(library, timing):
    rng = np.random.default_rng(4)
    n = 400
    if timing == "uniform":
        times = 0.25 + np.arange(n) * 1e-3
    elif timing == "accumulated":  # t += h in floating point: steps jitter by an ulp
        times = np.cumsum(np.full(n, 1e-3)) + 10.0
    elif timing == "random":
        times = np.cumsum(rng.choice([1e-3, 2e-3, 1.5e-3], n))
    else:  # uniform with repeated communication points and a change of step
        steps = np.where(rng.random(n) < 0.05, 0.0, 1e-3)
        steps[n // 2:] *= 2.5
        times = np.cumsum(steps)
    poses = np.cumsum(rng.normal(size=(n, 6)) * 1e-3, axis=0) + np.sin(times)[:, None]
    c, python = library.estimator(), PoseDerivativeEstimator()
    rates, accelerations = [], []
    expected_rates, expected_accelerations = [], []
    for t, pose in zip(times, poses, strict=True):
        rate, acceleration = c.update(float(t), pose)
        expected = python.update(float(t), pose.tolist())
        rates.append(rate)
        accelerations.append(acceleration)
        expected_rates.append(expected[0])
        expected_accelerations.append(expected[1])
    # The acceleration is a difference of large weights times nearly equal samples: its
    # rounding is eps * |pose| * sum |w| ~ 1e-16 * 1 * 1e6 / h^2-scale; 1e-9 of its range holds.
    assert H.relative_error(rates, expected_rates) <= TOLERANCE
    assert H.relative_error(accelerations, expected_accelerations) <= TOLERANCE
    with pytest.raises(ValueError) as refused:
        c.update(float(times[-1]) - 0.5, poses[0])
    with pytest.raises(ValueError) as python_refused:
        python.update(float(times[-1]) - 0.5, poses[0].tolist())
    assert str(refused.value) == str(python_refused.value)


def random_demands(rng, n):
    scale = rng.uniform(0.05, 1.0, (n, 1))  # many inside the limits, many beyond
    pose = rng.uniform(-1, 1, (n, 6)) * np.array([0.4, 0.4, 0.3, 0.4, 0.4, 0.5]) * scale
    velocity = rng.normal(size=(n, 6)) * np.array([0.5, 0.5, 0.4, 0.5, 0.5, 0.5]) * scale
    acceleration = rng.normal(size=(n, 6)) * 3.0 * scale
    return pose, velocity, acceleration


def test_safety_layer_and_cues_at_random_states(library):
    rng = np.random.default_rng(5)
    for trial in range(5):
        platform = Platform.default()
        parameters = random_washout(rng) if trial else WashoutParameters()
        c = library.cueing(H.platform_values(platform), H.washout_values(parameters))
        pose, velocity, acceleration = random_demands(rng, 2000)
        reference = limit_command(platform, pose, velocity, acceleration,
                                  parameters.stroke_margin)
        assert 0.2 < reference.limited.mean() < 0.95  # both branches well exercised
        got = [c.limit(np.concatenate(state)) for state in
               zip(pose, velocity, acceleration, strict=True)]
        commands = np.array([g[0] for g in got])
        scales = np.array([g[1] for g in got])
        borderline = np.abs(scales - reference.scale) > 1e-12
        assert borderline.sum() <= 2
        assert np.all(np.abs(scales - reference.scale) <= BISECTION_STEP * 1.0001)
        expected = np.hstack([reference.pose, reference.velocity, reference.acceleration])
        assert H.relative_error(commands[~borderline], expected[~borderline]) <= 1e-12
        force, rate = pilot_cues(platform, reference.pose, reference.velocity,
                                 reference.acceleration, parameters.pilot_station)
        cues = np.array([c.cues(command) for command in expected])
        assert H.relative_error(cues[:, :3], force) <= 1e-12
        assert H.relative_error(cues[:, 3:], rate) <= 1e-12


# -- washout and whole cueing ---------------------------------------------------------------

@pytest.mark.parametrize("seed", range(12))
def test_cueing_with_random_parameters(library, seed):
    rng = np.random.default_rng(100 + seed)
    platform, parameters = Platform.default(), random_washout(rng)
    dt = float(rng.choice([1e-3, 0.005, 0.01, 0.02, 1 / 60]))
    n = 600
    _, force, rate = synthetic_flight(n, dt, seed=seed, amplitude=rng.uniform(0.3, 2.0))
    force = force + rng.normal(size=force.shape) * 0.3  # a rough flight model
    reference = MotionCueing(platform, parameters, dt=dt).run(force, rate)
    c = library.cueing(H.platform_values(platform), H.washout_values(parameters))
    compare_series(c.run(force, rate, dt), reference, context=f"seed {seed}")
    # Sample by sample with a varying step (a new discretisation nearly every sample).
    steps = rng.choice([dt, 0.5 * dt, 2 * dt, dt * (1 + 1e-15)], n)
    python = MotionCueing(platform, parameters, dt=dt)
    c.reset()
    got, expected = [], []
    for k in range(n):
        result = c.step(force[k], rate[k], float(steps[k]))
        reference = python.step(force[k], rate[k], float(steps[k]))
        got.append(list(result.demand) + list(result.cue))
        expected.append(np.concatenate([reference.demand.pose, reference.demand.velocity,
                                        reference.demand.acceleration,
                                        reference.cue_specific_force,
                                        reference.cue_angular_rate]))
    got, expected = np.array(got), np.array(expected)
    for columns in range(0, 24, 3):
        assert H.relative_error(got[:, columns:columns + 3],
                                expected[:, columns:columns + 3]) <= TOLERANCE


def test_combined_tilt_limit_keeps_the_direction(library):
    """A sustained horizontal force beyond the limit: the tilt settles at the limit angle."""
    parameters = WashoutParameters(gain_x=1.0, gain_y=1.0, tilt_limit=0.15,
                                   tilt_rate_limit=1.0)
    c = library.cueing(H.platform_values(Platform.default()), H.washout_values(parameters))
    force, rate = np.array([4.0, -3.0, -9.80665]), np.zeros(3)
    for _ in range(3000):
        result = c.step(force, rate, 0.01)
    roll, pitch = result.demand[3], result.demand[4]
    # The cab's z axis (R e_z) from vertical: cos(tilt) = cos(roll) cos(pitch).
    assert math.acos(math.cos(roll) * math.cos(pitch)) == pytest.approx(0.15, abs=1e-9)
    # Direction: gravity in the cab's axes points along the force's (x, -y) in the platform.
    g_cab = np.array([-math.sin(pitch), math.cos(pitch) * math.sin(roll)])
    direction = np.array([4.0, 3.0]) / 5.0
    np.testing.assert_allclose(g_cab / np.hypot(*g_cab), direction, atol=1e-9)


@pytest.mark.parametrize("variant", ["defaults", "strong"])
def test_flight(library, flight, variant):
    times, force, rate, source = flight
    dt = float(times[1] - times[0])
    parameters = (WashoutParameters() if variant == "defaults" else
                  WashoutParameters(gain_x=3.0, gain_y=3.0, gain_z=3.0, break_x=0.8,
                                    break_y=0.8, break_z=1.0, gain_roll=3.0,
                                    gain_pitch=3.0, gain_yaw=3.0, break_yaw=0.2))
    platform = Platform.default()
    reference = MotionCueing(platform, parameters, dt=dt).run(force, rate)
    c = library.cueing(H.platform_values(platform), H.washout_values(parameters))
    worst, borderline = compare_series(c.run(force, rate, dt), reference, context=source)
    print(f"{source} ({variant}): {times.size} samples, worst relative error {worst:.2e}, "
          f"{int(reference.limited.sum())} limited, {borderline} borderline")


# -- every parameter perturbed ----------------------------------------------------------------

#: Values given to parameters whose perturbation by 7 % (or to 0.03) would say little or
#: make the configuration invalid.
PERTURBED = {"payload.Ixy": 150.0, "payload.Ixz": -90.0, "payload.Iyz": 60.0,
             # joint-angle limits the flight reaches: the safety layer acts on them
             "joint.base_max_angle": 0.08, "joint.platform_max_angle": 0.12}


def perturbed(values, index):
    """The value set with parameter `index` moved so that the configuration stays valid."""
    values = list(values)
    value = values[index]
    if PLATFORM_NAMES[index] in PERTURBED and len(values) == len(PLATFORM_NAMES):
        values[index] = PERTURBED[PLATFORM_NAMES[index]]
    else:
        values[index] = value * 1.07 if value != 0.0 else 0.03
    return values


@pytest.mark.parametrize("name", PLATFORM_NAMES + WASHOUT_NAMES)
def test_each_parameter_perturbed(library, flight, name):
    times, force, rate, _ = flight
    platform_values = H.platform_values(Platform.default())
    washout_values = H.washout_values(WashoutParameters(gain_x=1.5, gain_y=1.5, gain_z=1.5,
                                                        gain_yaw=2.0, break_yaw=0.2))
    if name in PLATFORM_NAMES:
        platform_values = perturbed(platform_values, PLATFORM_NAMES.index(name))
    else:
        washout_values = perturbed(washout_values, WASHOUT_NAMES.index(name))
    platform = Platform.from_parameters(dict(zip(PLATFORM_NAMES, platform_values, strict=True)))
    parameters = WashoutParameters.from_parameters(dict(zip(WASHOUT_NAMES, washout_values,
                                                            strict=True)))
    n = 6000
    dt = float(times[1] - times[0])
    reference = MotionCueing(platform, parameters, dt=dt).run(force[:n], rate[:n])
    c = library.cueing(platform_values, washout_values)
    compare_series(c.run(force[:n], rate[:n], dt), reference, context=name)
    # The legs along the command (pose mode, derivatives from the inputs).
    model = library.model()
    assert model.init(platform_values, washout_values, 0, True, [0.0] * 18)[0] == 0
    step = StepModel(platform)
    got, expected = [], []
    for k in range(0, n, 20):
        inputs = [*reference.pose[k], *reference.velocity[k], *reference.acceleration[k]]
        assert model.step(k * dt, dt, pose_inputs=inputs)[0] == 0
        got.append(list(model.outputs.legs) + [model.outputs.limits_ok])
        result = step.evaluate_relative(inputs[:6], inputs[6:12], inputs[12:])
        expected.append([*result.lengths, *result.velocities, *result.forces,
                         result.condition, result.limits_ok])
    got, expected = np.array(got), np.array(expected)
    for columns in (slice(0, 6), slice(6, 12), slice(12, 18), slice(18, 19)):
        assert H.relative_error(got[:, columns], expected[:, columns]) <= TOLERANCE
    assert np.array_equal(got[:, 19], expected[:, 19])


# -- validation -------------------------------------------------------------------------------

def _rules():
    """(platform changes, washout changes, input_mode): one bad configuration per rule."""
    rules = []
    for name in PLATFORM_NAMES:
        rules += [({name: math.nan}, {}, 0), ({name: math.inf}, {}, 0)]
    for name in ("base.radius", "platform.radius", "payload.mass", "payload.Ixx", "payload.Iyy",
                 "payload.Izz", "actuator.min_length", "actuator.max_length",
                 "actuator.max_velocity", "actuator.max_force",
                 "actuator.coulomb_smoothing_velocity", "neutral_height",
                 "joint.base_max_angle", "joint.platform_max_angle"):
        rules += [({name: 0.0}, {}, 0), ({name: -1.0}, {}, 0)]
    for name in ("actuator.diameter", "actuator.viscous_friction", "actuator.coulomb_friction",
                 "leg.cylinder_mass", "leg.cylinder_com", "leg.cylinder_inertia",
                 "leg.piston_mass", "leg.piston_com", "leg.piston_inertia", "gravity"):
        rules.append(({name: -0.5}, {}, 0))
    rules += [
        ({"payload.Ixx": 3400.0}, {}, 0), ({"payload.Iyy": 3400.0}, {}, 0),
        ({"payload.Izz": 3100.0}, {}, 0),
        # products of inertia: a tensor not positive definite; one positive definite whose
        # principal moments (500, 1800, 2500) break the triangle inequality
        ({"payload.Ixy": 1600.0}, {}, 0), ({"payload.Ixz": -1700.0, "payload.Iyz": 5.0}, {}, 0),
        ({"payload.Ixy": 1000.0}, {}, 0), ({"payload.Iyz": -900.0}, {}, 0),
        # joint-angle limits: at most pi/2 (which is no limit)
        ({"joint.base_max_angle": 1.5707963267948968}, {}, 0),
        ({"joint.platform_max_angle": 2.0}, {}, 0),
        ({"actuator.max_length": 1.5}, {}, 0), ({"actuator.max_length": 1.606}, {}, 0),
        ({"leg.cylinder_mass": 0.0}, {}, 0), ({"leg.piston_mass": 0.0}, {}, 0),
        ({"leg.cylinder_com": 1.7}, {}, 0), ({"leg.piston_com": 1.61}, {}, 0),
        ({"neutral_height": 2.5}, {}, 0), ({"neutral_height": 1.2}, {}, 0),
        ({"platform.pair_offset": 0.19101299543362338}, {}, 0),
        ({"base.pair_offset": -1.225671108990365}, {}, 0),
        ({"actuator.diameter": 0.5}, {}, 0),
        ({"actuator.max_length": 1.9}, {}, 0),
    ]
    for name in WASHOUT_NAMES:
        rules += [({}, {name: math.nan}, 1), ({}, {name: -math.inf}, 1)]
    for name in WASHOUT_NAMES[:25]:
        rules.append(({}, {name: -0.1}, 1))
    for name in WASHOUT_NAMES[3:12] + WASHOUT_NAMES[15:25]:
        rules.append(({}, {name: 0.0}, 1))
    rules += [({}, {"washout.tilt_damping": 0.9}, 1), ({}, {"washout.tilt_limit": math.pi / 2}, 1),
              ({}, {"washout.tilt_limit": 2.0}, 1), ({}, {"washout.stroke_margin": -0.01}, 1),
              ({}, {"washout.stroke_margin": 0.3}, 1),
              ({"neutral_height": 1.2323}, {"washout.stroke_margin": 0.01}, 1),
              ({}, {}, 2), ({}, {}, -1)]
    return rules


def _slave_failure(slave_class, platform, washout, mode):
    slave = slave_class(instance_name="rule")
    by_name = {v.name: v for v in slave.vars.values()}
    for name, value in [*platform.items(), *washout.items()]:
        by_name[name].setter(value)
    by_name["input_mode"].setter(mode)
    slave.exit_initialization_mode()
    return slave._failure


@pytest.mark.parametrize("rule", _rules(), ids=lambda r: repr(r))
def test_every_validation_rule(library, slave_class, rule):
    platform_changes, washout_changes, mode = rule
    platform_values = H.platform_values(Platform.default())
    washout_values = H.washout_values(WashoutParameters())
    for name, value in platform_changes.items():
        platform_values[PLATFORM_NAMES.index(name)] = value
    for name, value in washout_changes.items():
        washout_values[WASHOUT_NAMES.index(name)] = value
    expected = _slave_failure(slave_class, platform_changes, washout_changes, mode)
    assert expected, "the Python slave accepts this configuration"
    model = library.model()
    status, message = model.init(platform_values, washout_values, mode)
    assert status == -1
    # The one deliberate difference: safety.check_margin names its argument "margin".
    assert message == expected.replace("parameter: margin =", "parameter: washout.stroke_margin =")
    named = list(platform_changes) + list(washout_changes) or ["input_mode"]
    if "neutral_height: at the" not in message and "geometry:" not in message:
        assert any(name in message for name in named)
    # A failed instance refuses every step, saying why.
    status, refusal = model.step(0.0, 0.01)
    assert status == -1 and message in refusal


@pytest.mark.parametrize("name", WASHOUT_NAMES)
def test_washout_parameters_are_checked_in_pose_mode_too(library, slave_class, name):
    """Every parameter is validated whatever the input_mode: a NaN washout parameter fails
    pose mode's initialisation, in C as in the slave, with the same message."""
    expected = _slave_failure(slave_class, {}, {name: math.nan}, 0)
    assert expected == f"initialisation failed: bad washout parameter: {name} must be " \
                       f"finite, got nan"
    values = H.washout_values(WashoutParameters())
    values[WASHOUT_NAMES.index(name)] = math.nan
    status, message = library.model().init(H.platform_values(Platform.default()), values, 0)
    assert status == -1 and message == expected


# -- the model API against the pythonfmu slave ------------------------------------------------

class Slave:
    def __init__(self, slave_class, platform=None, washout=None, mode=0, derivatives=False,
                 pose_inputs=None, aircraft=None):
        self.slave = slave_class(instance_name="reference")
        self.by_name = {v.name: v for v in self.slave.vars.values()}
        for name, value in [*(platform or {}).items(), *(washout or {}).items()]:
            self.by_name[name].setter(value)
        self.by_name["input_mode"].setter(mode)
        self.by_name["derivatives_from_inputs"].setter(derivatives)
        self.set_inputs(pose_inputs, aircraft)
        self.slave.exit_initialization_mode()

    def set_inputs(self, pose_inputs=None, aircraft=None):
        if pose_inputs is not None:
            self.slave._inputs[:] = list(map(float, pose_inputs))
        if aircraft is not None:
            self.slave._aircraft[:] = list(map(float, aircraft))

    def step(self, t, h, pose_inputs=None, aircraft=None):
        self.set_inputs(pose_inputs, aircraft)
        before = len(self.slave.log_queue)
        ok = self.slave.do_step(t, h)
        return ok, [m.msg for m in self.slave.log_queue[before:]]

    def output_vector(self):
        s = self.slave
        return (list(s._outputs), list(s._cueing), bool(s._status[0]), s._status[1],
                bool(s._cueing_status[0]))


def assert_same_outputs(got, expected, context=""):
    legs, cueing, ok, violations, limited = got
    e_legs, e_cueing, e_ok, e_violations, e_limited = expected
    for columns in (slice(0, 6), slice(6, 12), slice(12, 18), slice(18, 19)):
        assert H.relative_error(legs[columns], e_legs[columns]) <= 1e-9 or (
            np.max(np.abs(np.subtract(legs[columns], e_legs[columns]))) <= 1e-9), context
    assert np.allclose(cueing, e_cueing, rtol=1e-9, atol=1e-12), context
    assert (ok, violations, limited) == (e_ok, e_violations, e_limited), context


def _default_values():
    return H.platform_values(Platform.default()), H.washout_values(WashoutParameters())


@pytest.mark.parametrize("derivatives", [True, False])
def test_pose_mode_is_the_slave_s(library, slave_class, derivatives):
    rng = np.random.default_rng(6)
    platform_values, washout_values = _default_values()
    n, h = 600, 1e-3
    t = np.arange(n) * h
    poses = np.column_stack([0.2 * np.sin(2 * np.pi * f * t + k) for k, f in
                             enumerate([0.5, 0.7, 1.1, 0.3, 0.9, 0.4])])
    poses[n // 2:] *= 2.5  # out of the workspace: the limits break, violations count
    inputs = np.hstack([poses, rng.normal(size=(n, 6)), rng.normal(size=(n, 6)) * 5])
    first = inputs[0].tolist()
    slave = Slave(slave_class, derivatives=derivatives, pose_inputs=first)
    model = library.model()
    assert model.init(platform_values, washout_values, 0, derivatives, first) == (0, "")
    assert_same_outputs(model.output_vector(), slave.output_vector(), "init")
    clock = 0.0
    for k in range(n):
        ok, log = slave.step(clock, h, pose_inputs=inputs[k])
        status, message = model.step(clock, h, pose_inputs=inputs[k])
        assert ok and status == 0 and message == ""
        assert_same_outputs(model.output_vector(), slave.output_vector(), f"step {k}")
        clock += h  # accumulated: the sample spacing jitters by rounding
    assert model.outputs.violations > 10


def test_cueing_mode_is_the_slave_s_along_the_flight(library, slave_class, flight):
    times, force, rate, _ = flight
    platform_values, washout_values = _default_values()
    washout = {"washout.gain_x": 3.0, "washout.gain_y": 3.0, "washout.gain_z": 3.0,
               "washout.break_x": 0.8, "washout.break_y": 0.8, "washout.gain_yaw": 3.0,
               "washout.break_yaw": 0.2}  # strong enough for the safety layer to act
    for name, value in washout.items():
        washout_values[WASHOUT_NAMES.index(name)] = value
    slave = Slave(slave_class, washout=washout, mode=1)
    model = library.model()
    assert model.init(platform_values, washout_values, 1) == (0, "")
    assert_same_outputs(model.output_vector(), slave.output_vector(), "init")
    assert model.outputs.cueing[8] == -9.80665
    n, h = 4000, float(times[1] - times[0])
    clock, limited = 0.0, 0
    for k in range(n):
        aircraft = [*force[k], *rate[k]]
        ok, _ = slave.step(clock, h, aircraft=aircraft)
        status, _ = model.step(clock, h, aircraft=aircraft)
        assert ok and status == 0
        assert_same_outputs(model.output_vector(), slave.output_vector(), f"step {k}")
        limited += model.outputs.limited
        clock += h
    assert limited > 50


def test_non_finite_inputs_are_refused_naming_them(library, slave_class):
    platform_values, washout_values = _default_values()
    cases = [(0, False, {"pose_inputs": [0.01, math.nan, 0, 0, math.inf, 0] + [0] * 12}),
             (0, False, {"pose_inputs": [0.0] * 6 + [math.nan] * 12}),  # unused: accepted
             (0, True, {"pose_inputs": [0.0] * 6 + [math.nan] + [0] * 10 + [-math.inf]}),
             (1, False, {"aircraft": [0, 0, -9.8, 0, math.nan, 0]}),
             (1, False, {"pose_inputs": [math.nan] * 18})]  # unused in input_mode 1
    for mode, derivatives, bad in cases:
        slave = Slave(slave_class, mode=mode, derivatives=derivatives)
        model = library.model()
        assert model.init(platform_values, washout_values, mode, derivatives)[0] == 0
        good = {"pose_inputs": [0.01, 0.0, 0.02, 0.0, 0.01, 0.0] + [0.0] * 12,
                "aircraft": [0.5, 0.0, -9.8, 0.0, 0.0, 0.1]}
        for k in range(5):
            assert model.step(0.01 * k, 0.01, **good)[0] == 0
            assert slave.step(0.01 * k, 0.01, **good)[0]
        state = model.snapshot()
        ok, log = slave.step(0.05, 0.01, **bad)
        status, message = model.step(0.05, 0.01, **bad)
        assert (status == 0) == ok
        if not ok:
            assert [message] == log
            assert model.snapshot() == state  # a refused step changes nothing
            assert model.step(0.05, 0.01, **good)[0] == 0  # the same point, good inputs
            assert slave.step(0.05, 0.01, **good)[0]
        for k in range(6, 10):
            assert model.step(0.01 * k, 0.01, **good)[0] == 0
            assert slave.step(0.01 * k, 0.01, **good)[0]
            assert_same_outputs(model.output_vector(), slave.output_vector(), f"{bad} {k}")


def test_a_copied_state_continues_bit_for_bit(library, flight):
    times, force, rate, _ = flight
    platform_values, washout_values = _default_values()
    for mode, derivatives in ((1, False), (0, False), (0, True)):
        a, b = library.model(), library.model()
        assert a.init(platform_values, washout_values, mode, derivatives)[0] == 0
        assert b.init(platform_values, washout_values, mode, derivatives)[0] == 0

        def inputs(k):
            pose = [0.1 * math.sin(0.01 * k + j) for j in range(6)]
            return {"pose_inputs": pose + [0.3] * 12, "aircraft": [*force[k], *rate[k]]}

        for k in range(300):
            a.step(k * 0.01, 0.01, **inputs(k))
        b.restore(a.snapshot())  # fmi2GetFMUstate / fmi2SetFMUstate
        for k in range(300, 900):
            a.step(k * 0.01, 0.01, **inputs(k))
            b.step(k * 0.01, 0.01, **inputs(k))
            assert bytes(a.outputs) == bytes(b.outputs)
        assert a.snapshot() == b.snapshot()


def test_instances_are_independent(library, flight):
    times, force, rate, _ = flight
    platform_values, washout_values = _default_values()
    alone, first, second = library.model(), library.model(), library.model()
    for model in (alone, first, second):
        assert model.init(platform_values, washout_values, 1)[0] == 0
    for k in range(500):
        aircraft = [*force[k], *rate[k]]
        alone.step(k * 0.01, 0.01, aircraft=aircraft)
        first.step(k * 0.01, 0.01, aircraft=aircraft)
        second.step(k * 0.02, 0.02, aircraft=[-v for v in aircraft])  # interleaved, different
        assert bytes(alone.outputs) == bytes(first.outputs)


# -- memory checking and speed ----------------------------------------------------------------

DRIVER = ROOT / "tests" / "fmu_scripts" / "step_flight_driver.c"


#: The flags of the valgrind build (tests/fmu_scripts/step_flight_driver.c): the strict C99
#: compile of the warnings check, with debug information and the library's exact arithmetic.
VALGRIND_FLAGS = ("-O2", "-g", "-std=c99", *WARNINGS, "-fno-fast-math", "-ffp-contract=off")


def compile_each(folder, flags) -> dict[str, subprocess.CompletedProcess]:
    """Each source of the step library compiled alone into ``folder`` with ``flags``."""
    compiler = require_compiler()
    return {source.name: subprocess.run(
        [*compiler, *flags, f"-I{native.SOURCE_DIR}", "-c", str(source), "-o",
         str(folder / (source.stem + ".o"))], capture_output=True, text=True, check=False)
        for source in native.sources()}


@pytest.fixture(scope="module")
def c99_objects(tmp_path_factory):
    """The step library's objects in strict C99 with the warnings as errors and the valgrind
    build's flags, compiled once for both tests that need them; with each compile's result."""
    folder = tmp_path_factory.mktemp("c99-objects")
    return folder, compile_each(folder, VALGRIND_FLAGS)


@pytest.mark.parametrize("standard", ["c99", "gnu17"])
def test_the_library_compiles_without_a_warning(tmp_path, standard, request):
    """Every file, in strict C99 and in GNU mode (FMPy's source build): no name clashes with
    the C library (glibc declares finite(), for one, in GNU mode), no warning."""
    if standard == "c99":
        _, done = request.getfixturevalue("c99_objects")
    else:
        done = compile_each(tmp_path, (f"-std={standard}", *WARNINGS, "-O2"))
    assert set(done) == {source.name for source in native.sources()}
    for name, result in done.items():
        assert result.returncode == 0, f"{name}: {result.stderr}"


def test_a_flight_under_valgrind(tmp_path, flight, c99_objects):
    compiler = require_compiler()
    if shutil.which("valgrind") is None:
        skip_or_fail("valgrind is not installed")
    times, force, rate, _ = flight
    data = tmp_path / "flight.bin"
    np.hstack([force, rate])[:3000].astype("<f8").tofile(data)
    objects, done = c99_objects
    assert all(result.returncode == 0 for result in done.values())
    program = tmp_path / "flight_driver"
    subprocess.run([*compiler, *VALGRIND_FLAGS, f"-I{native.SOURCE_DIR}", "-o", str(program),
                    str(DRIVER), *(str(objects / (source.stem + ".o"))
                                   for source in native.sources()), "-lm"], check=True)
    done = subprocess.run(["valgrind", "--tool=memcheck", "--error-exitcode=3",
                           "--leak-check=full", "--track-origins=yes", str(program), str(data)],
                          capture_output=True, text=True, timeout=900, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "ERROR SUMMARY: 0 errors" in done.stderr


def test_hexastep_c_alone_still_serves_the_pose_step(tmp_path):
    """hexastep.c alone, built with native's flags, passes step_model's check."""
    from hexamodel.step.reference import step_model

    target = tmp_path / native.kernel_filename()
    subprocess.run([*require_compiler(), *native.CFLAGS, f"-I{native.SOURCE_DIR}", "-o",
                    str(target), str(native.KERNEL_SOURCE), "-lm"], check=True)
    alone = native.load_kernel(target)
    assert not alone.complete
    model = step_model(Platform.default(), kernel=alone)
    assert isinstance(model, native.NativeStepModel)
    with pytest.raises(native.KernelError, match="not the whole step"):
        compiled.CompiledModel(alone)


# -- MotionCueing on the compiled kernel, the per-user build ----------------------------------

STRONG = WashoutParameters(gain_x=3.0, gain_y=3.0, gain_z=3.0, break_x=0.8, break_y=0.8,
                           gain_yaw=3.0, break_yaw=0.2)


def _cueing_series(n=3000, dt=0.01):
    _, force, rate = synthetic_flight(n, dt, seed=11, amplitude=1.5)
    return force, rate


def test_motion_cueing_runs_compiled_and_equals_numpy():
    require_compiler()
    platform = Platform.default()
    force, rate = _cueing_series()
    fast = MotionCueing(platform, STRONG, compiled=True)
    slow = MotionCueing(platform, STRONG, compiled=False)
    assert (fast.backend, slow.backend) == ("compiled", "numpy")
    got, expected = fast.run(force, rate), slow.run(force, rate)
    assert expected.limited.sum() > 50 and not expected.limited.all()
    assert np.array_equal(got.limited, expected.limited)
    for name in ("pose", "velocity", "acceleration", "scale", "cue_specific_force",
                 "cue_angular_rate"):
        assert H.relative_error(getattr(got, name), getattr(expected, name)) <= TOLERANCE, name
    for name in ("pose", "velocity", "acceleration"):
        assert H.relative_error(getattr(got.demand, name),
                                getattr(expected.demand, name)) <= TOLERANCE
    # step, run and reset on one backend stay consistent: stepping continues the run.
    fast.reset()
    slow.reset()
    fast.run(force[:100], rate[:100])
    slow.run(force[:100], rate[:100])
    for k in range(100, 160):
        a, b = fast.step(force[k], rate[k], 0.01 if k % 7 else 0.02), slow.step(
            force[k], rate[k], 0.01 if k % 7 else 0.02)
        assert np.allclose(a.pose, b.pose, rtol=1e-9, atol=1e-12)
        assert np.allclose(a.cue_specific_force, b.cue_specific_force, rtol=1e-9, atol=1e-12)
        assert a.limited == b.limited and np.shape(a.scale) == np.shape(b.scale) == ()
    assert fast.filter.dt == slow.filter.dt  # the last dt given is the step of run
    tail_a, tail_b = fast.run(force[160:300], rate[160:300]), slow.run(force[160:300],
                                                                       rate[160:300])
    assert H.relative_error(tail_a.pose, tail_b.pose) <= TOLERANCE


def test_motion_cueing_falls_back_to_numpy_where_it_must(monkeypatch):
    platform = Platform.default()
    monkeypatch.setenv("HEXAMODEL_NO_NATIVE", "1")
    assert native.shared_kernel() is None
    assert MotionCueing(platform).backend == "numpy"
    with pytest.raises(native.KernelError, match="no compiled step library"):
        MotionCueing(platform, compiled=True)
    monkeypatch.delenv("HEXAMODEL_NO_NATIVE")
    require_compiler()
    from hexamodel.model.geometry import JointGeometry

    joints = Platform(JointGeometry(platform.base_joints, platform.platform_joints),
                      platform.payload, platform.actuator,
                      neutral_height=platform.neutral_pose[2])
    assert MotionCueing(joints).backend == "numpy"  # explicit joints: numpy only
    with pytest.raises(native.KernelError, match="seed-layout"):
        MotionCueing(joints, compiled=True)


def test_a_disagreeing_compiled_cueing_warns_and_numpy_runs(monkeypatch):
    require_compiler()
    from hexamodel.cueing import pipeline

    monkeypatch.setattr(pipeline, "_verdicts", {})
    original = WashoutFilter._tilt_target
    monkeypatch.setattr(WashoutFilter, "_tilt_target",
                        lambda self, force: 1.01 * original(self, force))
    with pytest.warns(pipeline.CompiledCueingWarning, match="disagrees with numpy"):
        cueing = MotionCueing(Platform.default())
    assert cueing.backend == "numpy"
    with pytest.raises(RuntimeError, match="disagrees"):
        MotionCueing(Platform.default(), compiled=True)


def test_the_check_excitation_reaches_the_safety_layer_and_the_tilt_limit():
    from hexamodel.cueing.pipeline import check_excitation

    parameters = WashoutParameters()
    force, rate, dt = check_excitation(parameters, 0.01)
    result = MotionCueing(Platform.default(), parameters, dt=dt, compiled=False).run(force,
                                                                                     rate)
    assert 0 < result.limited.sum() < len(force)
    roll, pitch = result.demand.pose[:, 3], result.demand.pose[:, 4]
    tilt = np.arccos(np.cos(roll) * np.cos(pitch))
    assert np.max(tilt) > 0.9 * parameters.tilt_limit


def test_shared_kernel_builds_once_per_user_and_never_raises(tmp_path, monkeypatch):
    """Two processes building into an empty cache at once both load a whole library, the one
    file left in the cache (each compiles into a file of its own and renames it into place;
    a third process would race the same way, at another compile's cost). This process then
    finds that build (once per user: not rebuilt), keeps it (once per process), and gets None,
    not an error, where the compiler fails. The builds run with CC="cc -ffast-math", which the
    build must override: the step's limit check relies on NaN comparing false."""
    from fmu_support import checkout_env

    fast_math = f"{require_compiler()[0]} -ffast-math"
    cache = tmp_path / "cache"
    env = checkout_env() | {"XDG_CACHE_HOME": str(cache), "CC": fast_math}
    script = ("from hexamodel.step.native import shared_kernel; k = shared_kernel(); "
              "print(k.path if k is not None and k.complete else 'none')")
    processes = [subprocess.Popen([__import__("sys").executable, "-c", script], env=env,
                                  stdout=subprocess.PIPE, text=True) for _ in range(2)]
    paths = {process.communicate(timeout=300)[0].strip() for process in processes}
    assert len(paths) == 1 and "none" not in paths
    built = Path(paths.pop())
    assert [p.name for p in built.parent.iterdir()] == [native.kernel_filename()]
    assert built.parent.parent == cache / "hexamodel"
    made = built.stat().st_mtime_ns
    monkeypatch.setenv("XDG_CACHE_HOME", str(cache))
    monkeypatch.setenv("CC", fast_math)
    monkeypatch.setattr(native, "_shared", {})
    kernel = native.shared_kernel()
    assert kernel is not None and kernel.complete
    assert kernel.path == built and built.stat().st_mtime_ns == made  # reused, not rebuilt
    model = native.NativeStepModel(Platform.default(), kernel)
    zero = [0.0] * 6
    assert not model.evaluate_relative(zero, [math.nan] * 6, zero).limits_ok
    assert model.evaluate_relative(zero, zero, zero).limits_ok
    assert native.shared_kernel() is kernel  # once per process
    assert [p.name for p in built.parent.iterdir()] == [native.kernel_filename()]
    monkeypatch.setattr(native, "_shared", {})
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    assert native.shared_kernel() is None  # another compiler, which fails: None, no error
