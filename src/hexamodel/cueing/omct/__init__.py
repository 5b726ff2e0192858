"""The Objective Motion Cueing Test (OMCT): frequency responses of the whole motion system.

The OMCT (ICAO Doc 9625 ed. 3/4, Attachment F; Hosman & Advani, Aeronautical Journal 2016)
drives the motion system with one sinusoid of the aircraft's motion at the pilot reference
point and compares the simulator's motion at the same point with it, at twelve frequencies,
in ten tests (:data:`TESTS`): six direct ones (θ→θ, φ→φ, ψ→ψ, f_x→f_x, f_y→f_y, f_z→f_z)
and four cross-couplings (θ→f_x, φ→f_y, f_x→θ, f_y→φ).

**Inputs** (aircraft body axes, SI; what a flight model gives at the pilot reference point,
the centre of the aircraft's rotation in these tests):

- rotational test, angle ``A e(t) sin(w t)`` about one axis: its body rate is the angle's
  exact derivative (one axis, so Euler rate = body rate) and its specific force is gravity's
  share, ``f = -R^T (0, 0, g)``: pitch ``(g sin θ, 0, -g cos θ)``, roll
  ``(0, -g sin φ, -g cos φ)``, yaw ``(0, 0, -g)``;
- translational test: ``f = (0, 0, -g) + A e(t) sin(w t)`` along one axis, no rotation.

``e(t)`` fades in smoothly (``10 x^3 - 15 x^4 + 6 x^5``, ``x = t / T_f``, so that rate and
acceleration stay continuous), then stays at 1
for a settling time and the whole periods that are measured (:class:`OmctOptions`). The
sampling step is shortened slightly per frequency so that a period is a whole number of
samples: the single-bin DFT over whole periods then sees no leakage from the harmonics.

**Outputs**: the simulator's attitude (aerospace angles) or the specific force at the
pilot's head (:func:`hexamodel.cueing.cues.pilot_cues`, aircraft axes), over the measured
periods; gain ``|Y| / |U|`` and phase ``arg(Y / U)`` of the fundamentals of output ``Y`` and
input ``U``, and the distortion: the RMS of what is left of the output after its mean and
fundamental, over the fundamental's RMS.

**Chains**: ``"commanded"``, the washout and the safety layer (:class:`MotionCueing`), the
simulator's motion being the commanded pose; ``"platform"``, that command through the legs'
inverse kinematics, the leg servo :class:`hexamodel.dynamics.control.PDGravity` and the
platform's forward dynamics with the legs' mass and friction
(:func:`hexamodel.dynamics.forward.step`, RK4), the simulator's motion being the simulated
pose. All runs are integrated as one batch per worker at the common step ``dt`` and
interpolated back to each frequency's own samples (see "the batched platform chain" below:
within 1.2e-4 in gain and 0.07° in phase of integrating each frequency at its own step, a
tenth of RK4's own error there).

**Limits**: a point is ``limited`` when, anywhere in its run, the safety layer scaled the
command, the tilt coordination's angle or rate limit acted (judged from the input: the
scaled specific force's tilt, ``asin(K |f_xy| / g)`` beyond ``tilt_limit``, or the tilt
target moving faster than ``tilt_rate_limit``), and in the ``platform`` chain also when an
actuator force exceeded ``max_force`` or a leg left its stroke. The MPC
(``OmctOptions.algorithm="mpc"``) has no tilt-coordination channel: its points are limited
where the safety layer acted, a sample fell back to the classical washout, or one of its own
leg or tilt constraints was reached (``"mpc_bound"``: the MPC is then nonlinear).

The input amplitudes and the fidelity regions are data (:func:`read_amplitudes`,
:func:`read_regions`); the shipped amplitude table is NOT ICAO's (whose numbers this project
could not obtain) but this platform's, by the rule in its file (:func:`derive_amplitudes`).

The package's modules, one job each: :mod:`~hexamodel.cueing.omct.definition` (the tests,
their inputs and the options), :mod:`~hexamodel.cueing.omct.response` (the single-bin DFT and
a run's gain, phase and distortion), :mod:`~hexamodel.cueing.omct.commanded` (the commanded
chain and its limits), :mod:`~hexamodel.cueing.omct.servo_chain` (one frequency's platform
chain on its own grid), :mod:`~hexamodel.cueing.omct.lanes` (the batched platform chain: pieces,
lanes, Hermite interpolation), :mod:`~hexamodel.cueing.omct.runner` (:func:`run_omct`, the
mappers, :class:`OmctResult`), :mod:`~hexamodel.cueing.omct.files` (the amplitude and region
files) and :mod:`~hexamodel.cueing.omct.amplitudes` (the amplitude rule).
"""

from hexamodel.cueing.omct.amplitudes import AMPLITUDE_CAPS, derive_amplitudes
from hexamodel.cueing.omct.commanded import tilt_limits_acted
from hexamodel.cueing.omct.definition import (
    ALGORITHMS,
    CHAINS,
    FREQUENCIES,
    SIGNALS,
    TESTS,
    OmctInput,
    OmctOptions,
    OmctTest,
    omct_input,
)
from hexamodel.cueing.omct.files import (
    AMPLITUDE_RULE,
    OmctRegions,
    read_amplitudes,
    read_regions,
    write_amplitudes,
)
from hexamodel.cueing.omct.response import OmctPoint, fundamental
from hexamodel.cueing.omct.runner import Mapper, OmctResult, run_omct, serial_mapper

__all__ = [
    "ALGORITHMS", "AMPLITUDE_CAPS", "AMPLITUDE_RULE", "CHAINS", "FREQUENCIES", "SIGNALS",
    "TESTS", "Mapper", "OmctInput", "OmctOptions", "OmctPoint", "OmctRegions", "OmctResult",
    "OmctTest", "derive_amplitudes", "fundamental", "omct_input", "read_amplitudes",
    "read_regions", "run_omct", "serial_mapper", "tilt_limits_acted", "write_amplitudes",
]
