"""Cost of one co-simulation step through FMPy: the HexaPlatform FMUs beside two empty FMUs.

One step is what a host does every communication point: set the inputs, ``doStep``, get the
outputs of pose input (19 Reals, a Boolean, an Integer; the motion-cueing outputs
``command.*``, ``cue.*`` and ``cueing.limited`` are not read, as the empty FMUs have no
counterpart of them, also in ``input_mode`` 1). The FMUs, all built in this run and measured
in interleaved rounds (the best round of each is kept):

- the empty pythonfmu FMU (``benchmarks/EmptyPlatform.py``): HexaPlatform's interface shape,
  ``doStep`` returns at once: pythonfmu's and FMPy's own per-call cost;
- a do-nothing C FMU: the standalone FMU's FMI layer and variables (``fmu_src/``)
  over a step that does nothing: FMPy's own per-call cost with a C FMU;
- ``HexaPlatformC.fmu``, the standalone C FMU (FMI 2.0, :mod:`hexamodel.fmi.standalone`);
- ``HexaPlatform.fmu`` (pythonfmu) as built here (with the compiled step library when a C
  compiler is found: the whole step in C) and built with ``--no-native`` (the Python step).

Usage: ``python benchmarks/fmu_step.py [--steps N] [--rounds R]``
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from hexamodel.fmi import standalone  # noqa: E402
from hexamodel.fmi.build import build_fmu, bundled_kernel  # noqa: E402
from hexamodel.fmi.host import FmuSession  # noqa: E402
from hexamodel.step.contract import AIRCRAFT_INPUTS, INPUTS  # noqa: E402

#: The do-nothing C FMU's model: hexa_model.h's three functions, doing nothing.
NULL_MODEL = """#include <string.h>
#include "hexa_model.h"
struct hexa_model { int unused; };
size_t hexa_model_size(void) { return sizeof(struct hexa_model); }
int hexa_model_init(hexa_model *m, const hexa_config *c, const hexa_inputs *i, hexa_outputs *o,
                    char *message, size_t size)
{ (void)c; (void)i; (void)o; (void)size; memset(m, 0, sizeof *m); message[0] = 0; return 0; }
int hexa_model_step(hexa_model *m, double t, double h, const hexa_inputs *i, hexa_outputs *o,
                    char *message, size_t size)
{ (void)m; (void)t; (void)h; (void)i; (void)o; (void)message; (void)size; return 0; }
"""

#: Parameters that make the default platform the seed's model (massless legs, no friction).
SEED_MODEL_ZEROS = ("leg.cylinder_mass", "leg.cylinder_com", "leg.cylinder_inertia",
                    "leg.piston_mass", "leg.piston_com", "leg.piston_inertia",
                    "actuator.viscous_friction", "actuator.coulomb_friction")

#: Outputs of motion cueing (input_mode 1), which a pose-input host has no use for.
CUEING_OUTPUTS = ("command.", "cue.", "cueing.")


def empty_fmu(dest: Path) -> Path:
    from pythonfmu import FmuBuilder

    return Path(FmuBuilder.build_FMU(ROOT / "benchmarks" / "EmptyPlatform.py", dest=dest))


def null_c_fmu(dest: Path) -> Path:
    """The standalone FMU's FMI layer over a step that does nothing (linux64), as an FMU."""
    import zipfile

    dest.mkdir(parents=True, exist_ok=True)
    header = dest / standalone.HEADER
    header.write_text(standalone.variables_header(standalone.TABLE))
    model = dest / "null_model.c"
    model.write_text(NULL_MODEL)
    fmi = standalone.FMI_SOURCE_DIR
    step = standalone.STEP_SOURCE_DIR
    sources = [fmi / "fmi2.c", fmi / "hexa_fmu.c", fmi / "hexa_fmu.h", header, model,
               step / "hexa_model.h", step / "hexa_format.c", step / "hexa_format.h"]
    binary = dest / f"{standalone.FMI2_IDENTIFIER}.so"
    standalone.compile_binary(sources, binary, "linux64")
    fmu = dest / "NullC.fmu"
    with zipfile.ZipFile(fmu, "w") as archive:
        archive.writestr("modelDescription.xml",
                         standalone.model_description_2(standalone.TABLE, ["null_model.c"]))
        archive.write(binary, f"binaries/linux64/{binary.name}")
    return fmu


class Stepper:
    """An initialised instance and the value references one step sets and gets."""

    def __init__(self, fmu: Path, inputs: int, exact: bool | None,
                 seed_model: bool = False, cueing: bool = False) -> None:
        start = {} if exact is None else {"derivatives_from_inputs": exact}
        if seed_model:  # massless legs, no friction: the payload-only model of the seed
            start.update({name: 0.0 for name in SEED_MODEL_ZEROS})
        if cueing:
            start["input_mode"] = 1
        self.session = FmuSession(fmu, start)
        variables = self.session.model_description.modelVariables
        names = {v.name for v in variables}
        if cueing and set(AIRCRAFT_INPUTS) <= names:
            wanted = list(AIRCRAFT_INPUTS[:inputs])
        elif set(INPUTS) <= names:
            wanted = list(INPUTS[:inputs])
        else:  # the empty pythonfmu FMU: its first inputs
            wanted = [v.name for v in variables if v.causality == "input"][:inputs]
        refs = {v.name: v.valueReference for v in variables}
        self.inputs = [refs[name] for name in wanted]
        self.offset = -9.80665 if cueing else 0.0  # aircraft.f_z near -g, the others near 0
        outputs = [v for v in variables
                   if v.causality == "output" and not v.name.startswith(CUEING_OUTPUTS)]
        self.reals = [v.valueReference for v in outputs if v.type == "Real"]
        self.booleans = [v.valueReference for v in outputs if v.type == "Boolean"]
        self.integers = [v.valueReference for v in outputs if v.type == "Integer"]
        self.time = 0.0

    def run(self, steps: int) -> float:
        """Mean wall time of one set-doStep-get [s] over ``steps`` steps."""
        fmu, h = self.session.fmu, 1e-3
        inputs, reals, booleans, integers = self.inputs, self.reals, self.booleans, self.integers
        values = [0.0] * len(inputs)
        f_z = 2 if self.offset else -1  # the slot of aircraft.f_z in input_mode 1
        start = time.perf_counter()
        t = self.time
        for _ in range(steps):
            s = 0.05 * math.sin(3.0 * t)
            for k in range(len(values)):
                values[k] = s
            if f_z >= 0:
                values[f_z] = self.offset + s
            fmu.setReal(inputs, values)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            fmu.getReal(reals)
            fmu.getBoolean(booleans)
            fmu.getInteger(integers)
            t += h
        self.time = t
        return (time.perf_counter() - start) / steps


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000, help="steps per round")
    parser.add_argument("--rounds", type=int, default=25, help="interleaved rounds")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as temp:
        temp = Path(temp)
        platform_fmu = build_fmu(temp / "compiled" / "HexaPlatform.fmu")
        python_fmu = build_fmu(temp / "python" / "HexaPlatform.fmu", native=False)
        step = ("compiled step library" if bundled_kernel(platform_fmu)
                else "Python step (no compiler)")
        baseline_fmu = empty_fmu(temp)
        c_fmu = standalone.build_fmus(temp / "standalone", ["linux64"], ("2.0",))["2.0"]
        null_fmu = null_c_fmu(temp / "null")
        groups = [
            ("pose mode, 6 pose inputs (estimated rates)", [
                ("empty pythonfmu FMU", Stepper(baseline_fmu, 6, None)),
                ("do-nothing C FMU", Stepper(null_fmu, 6, False)),
                ("HexaPlatformC (standalone C)", Stepper(c_fmu, 6, False)),
                (f"HexaPlatform (pythonfmu), {step}", Stepper(platform_fmu, 6, False)),
                ("HexaPlatform (pythonfmu), Python step", Stepper(python_fmu, 6, False))]),
            ("pose mode, 18 inputs (derivatives_from_inputs)", [
                ("empty pythonfmu FMU", Stepper(baseline_fmu, 18, None)),
                ("do-nothing C FMU", Stepper(null_fmu, 18, True)),
                ("HexaPlatformC (standalone C)", Stepper(c_fmu, 18, True)),
                (f"HexaPlatform (pythonfmu), {step}", Stepper(platform_fmu, 18, True)),
                ("HexaPlatform (pythonfmu), Python step", Stepper(python_fmu, 18, True))]),
            ("motion cueing (input_mode 1), 6 aircraft inputs", [
                ("empty pythonfmu FMU", Stepper(baseline_fmu, 6, None)),
                ("do-nothing C FMU", Stepper(null_fmu, 6, None, cueing=True)),
                ("HexaPlatformC (standalone C)", Stepper(c_fmu, 6, None, cueing=True)),
                (f"HexaPlatform (pythonfmu), {step}",
                 Stepper(platform_fmu, 6, None, cueing=True)),
                ("HexaPlatform (pythonfmu), Python step",
                 Stepper(python_fmu, 6, None, cueing=True))]),
        ]
        steppers = [stepper for _, group in groups for _, stepper in group]
        best = {id(stepper): math.inf for stepper in steppers}
        for stepper in steppers:
            stepper.run(500)  # warm up
        counts = {(len(s.reals), len(s.booleans), len(s.integers)) for s in steppers}
        if len(counts) != 1:
            raise RuntimeError(f"the cases read different outputs: {counts}")
        for _ in range(args.rounds):
            for stepper in steppers:
                best[id(stepper)] = min(best[id(stepper)], stepper.run(args.steps))
        messages = [m for _, group in groups for _, s in group for m in s.session.messages]
        for stepper in steppers:
            stepper.session.close()
    print(f"one set-doStep-get through FMPy's FMU2Slave (best of {args.rounds} rounds of "
          f"{args.steps} steps)\n")
    print("| case | per step [µs] | over the empty pythonfmu FMU [µs] | / empty pythonfmu | "
          "over the do-nothing C FMU [µs] |")
    print("|---|---:|---:|---:|---:|")
    for title, group in groups:
        print(f"| **{title}** | | | | |")
        empty, null = best[id(group[0][1])], best[id(group[1][1])]
        for name, stepper in group:
            cost = best[id(stepper)]
            print(f"| {name} | {cost * 1e6:.1f} | {(cost - empty) * 1e6:.1f} | "
                  f"{cost / empty:.2f} | {(cost - null) * 1e6:.1f} |")
    c_pose, c_cueing = best[id(groups[0][1][2][1])], best[id(groups[2][1][2][1])]
    print(f"\nHexaPlatformC, motion cueing / pose mode (6 inputs): {c_cueing / c_pose:.2f}")
    warnings = sorted({m[2] for m in messages if m[0] == 1})
    for warning in warnings:  # e.g. a compiled cueing that disagrees with numpy
        print(f"FMU warning: {warning}")
    sys.stdout.flush()
    os._exit(0)  # the pythonfmu FMUs are freed: leave as docs/fmu.md says


if __name__ == "__main__":
    main()
