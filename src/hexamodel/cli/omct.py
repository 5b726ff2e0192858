"""``hexamodel omct``: the Objective Motion Cueing Test of a platform and its washout."""

from __future__ import annotations

import argparse
import contextlib
import csv
import html
import json
import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from hexamodel.cli import common
from hexamodel.cli.common import add_config_argument, load_config


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "omct", help="Objective Motion Cueing Test: frequency responses of the whole chain",
        description="Run the ten OMCT tests at the twelve frequencies 0.1 ... 15.849 rad/s "
        "through the washout of --config (and, in the platform chain, the legs' servo and "
        "the platform's dynamics) and print gain and phase per test. The input amplitudes "
        "are this project's own (the ICAO table was not available; see docs/omct.md). The "
        "runs are shared among the workers of a local Dask cluster (--workers, default 2; "
        "--workers 1: in this process, without Dask) or of a running one (--scheduler).",
    )
    add_config_argument(parser)
    parser.add_argument("--chain", choices=("commanded", "platform"), default="platform",
                        help="commanded: washout and safety layer; platform: also the servo "
                        "and the platform's forward dynamics (default)")
    parser.add_argument("--algorithm", choices=("classical", "mpc"), default="classical",
                        help="the cueing driven: classical washout (default) or model-"
                        "predictive cueing (needs casadi; compiled, no time budget; over "
                        "100 times slower: see --frequencies)")
    common.add_mpc_file_argument(parser)
    parser.add_argument("--frequencies", type=int, nargs="+", metavar="K",
                        help="run only these frequency indices 0 .. 11 (omega = "
                        "10**(0.2 K - 1) rad/s); the others are left empty (default: all twelve)")
    parser.add_argument("--tests", type=int, nargs="+", metavar="N",
                        help="run only these tests 1 .. 10; the others are left empty, and out "
                        "of the table and the plots (default: all ten)")
    parser.add_argument("--scale", type=float, default=1.0, metavar="FACTOR",
                        help="multiply every input amplitude by this factor (default: 1)")
    parser.add_argument("--amplitudes", type=Path, metavar="FILE.csv",
                        help="input amplitudes: test, k, omega_rad_s, amplitude (default: the "
                        "shipped table)")
    parser.add_argument("--regions", type=Path, metavar="FILE.csv",
                        help="fidelity regions to draw: test, k, gain_min, gain_max, "
                        "phase_min_deg, phase_max_deg (the shipped file holds none)")
    common.add_cluster_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--out", type=Path, metavar="DIR",
                        help="write omct.json, omct.csv, omct.png and omct.html there (a new "
                        "folder, or an empty one)")
    parser.add_argument("--png", type=Path, metavar="FILE.png",
                        help="write the Bode plots (omct.png of --out) to this file (needs "
                        "matplotlib; an existing file is replaced at the end)")
    common.add_output_arguments(parser)
    parser.add_argument("--derive-amplitudes", type=Path, metavar="FILE.csv",
                        help="instead: derive an amplitude table for this platform and "
                        "washout by the documented rule and write it")
    parser.set_defaults(run=run)


#: Width of a table cell: a gain's ``.3g`` (at most 9 characters, ``-1.23e-05``), the mark
#: of a limited point and a space before it, so no two values touch.
CELL = 11
#: The label over the frequency columns, naming their unit (the text table's is 16 characters,
#: its label column's width; the HTML table's is the same).
FREQUENCY_HEADER = "test \\ ω [rad/s]"
#: What a frequency that ran for some tests but not for this one shows.
NOT_RUN = "not run"


def table_lines(result) -> list[str]:
    """The text table of an OMCT: per test a row of gains (``*`` where a limit acted) and a
    row of phases [deg], one column per frequency that was run (those not run for any test,
    and the tests not run at any frequency, are left out and named below; a point not run in
    a column that was shows ``not run``)."""
    measured = np.isfinite(result.gain)
    columns = [k for k in range(len(result.frequencies)) if measured[:, k].any()]
    idle = [test.number for i, test in enumerate(result.tests) if not measured[i].any()]
    lines = [f"OMCT, {result.chain} chain, {result.algorithm} cueing: gain (output/input, "
             "SI) and phase [deg] in (-180, 180]; * = a limit acted",
             f"{FREQUENCY_HEADER:<16}" + "".join(f"{result.frequencies[k]:>{CELL - 1}.3g} "
                                       for k in columns)]
    for i, test in enumerate(result.tests):
        if test.number in idle and columns:
            continue
        gains, phases = [], []
        for k in columns:
            if not measured[i, k]:
                gains.append(f"{NOT_RUN:>{CELL - 1}} ")
                phases.append(" " * CELL)
                continue
            mark = "*" if result.limited[i, k] else " "
            gains.append(f"{result.gain[i, k]:>{CELL - 1}.3g}{mark}")
            phases.append(f"{result.phase_deg[i, k]:>{CELL - 2}.0f}° ")
        lines.append(f"{f'{test.number:>2} {test.input}->{test.output}':<16}" + "".join(gains))
        lines.append(" " * 16 + "".join(phases))
    skipped = [k for k in range(len(result.frequencies)) if k not in columns]
    if not columns:
        lines.append("no frequency was run")
    elif skipped:
        lines.append("not run: " + ", ".join(f"{result.frequencies[k]:.3g}" for k in skipped)
                     + " rad/s (k = " + " ".join(str(k) for k in skipped) + ")")
    if idle and columns:
        lines.append("tests not run: " + " ".join(str(number) for number in idle))
    return [line.rstrip() for line in lines]


def write_csv(path: Path, result) -> None:
    with open(path, "w", newline="", encoding="utf-8") as stream:
        writer = csv.writer(stream)
        writer.writerow(["test", "input", "output", "k", "omega_rad_s", "amplitude", "gain",
                         "phase_deg", "distortion", "limited", "limits"])
        for i, test in enumerate(result.tests):
            for k, omega in enumerate(result.frequencies):
                writer.writerow([test.number, test.input, test.output, k, f"{omega:.6g}",
                                 f"{result.amplitude[i, k]:.6g}", f"{result.gain[i, k]:.6g}",
                                 f"{result.phase_deg[i, k]:.4f}",
                                 f"{result.distortion[i, k]:.4g}",
                                 int(result.limited[i, k]), " ".join(result.limits[i][k])])


def write_html(path: Path, result, regions, title: str) -> None:
    measured = np.isfinite(result.gain)
    columns = [k for k in range(len(result.frequencies)) if measured[:, k].any()]
    rows = []
    for i, test in enumerate(result.tests):
        if not measured[i].any():
            continue  # a test not run at any frequency: named below the table
        cells = "".join(
            f"<td class='{'lim' if result.limited[i, k] else ''}'>{result.gain[i, k]:.3g}<br>"
            f"{result.phase_deg[i, k]:.0f}°</td>" if measured[i, k] else f"<td>{NOT_RUN}</td>"
            for k in columns)
        rows.append(f"<tr><th>{test.number}: {test.input} → {test.output}</th>{cells}</tr>")
    head = "".join(f"<th>{result.frequencies[k]:.3g}</th>" for k in columns)
    idle = [str(test.number) for i, test in enumerate(result.tests) if not measured[i].any()]
    idle = f"<p>Tests not run: {' '.join(idle)}.</p>" if idle else ""
    source = html.escape(regions.source) if regions.defined() else (
        "none: no published region could be obtained (docs/omct.md)")
    text = f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1400px}}
table{{border-collapse:collapse;font-size:12px}}td,th{{border:1px solid #ccc;padding:3px 6px;
text-align:right}}td.lim{{background:#fdd}}img{{max-width:100%}}</style></head><body>
<h1>{html.escape(title.split(' | ')[0])}</h1>
<p>Chain: <b>{result.chain}</b>. Gain: output over input amplitude (SI: rad, m/s²); phase
in degrees, in (−180°, 180°]; frequencies and tests not run are left out. Red cells: a limit
acted (safety layer, tilt angle or rate, leg force or stroke).
Input {html.escape(title.split(' | ')[-1])}. Fidelity regions:
{source}.</p>
<table><tr><th>{html.escape(FREQUENCY_HEADER)}</th>{head}</tr>{''.join(rows)}</table>
{idle}
<h2>Bode plots</h2><img src="omct.png" alt="OMCT Bode plots">
<p>Data: <a href="omct.json">omct.json</a>, <a href="omct.csv">omct.csv</a>.</p>
</body></html>
"""
    path.write_text(text, encoding="utf-8")


@contextlib.contextmanager
def runs_where(args: argparse.Namespace) -> Iterator[tuple[object | None, int]]:
    """``(mapper, workers)`` for :func:`hexamodel.cueing.omct.run_omct`: this process for
    ``--workers 1`` (no Dask), else a Dask cluster (``--scheduler`` or a local one of
    ``--workers`` processes), closed on exit. A missing Dask is one line naming its extra."""
    if args.scheduler is None and args.workers == 1:
        yield None, 1
        return
    from hexamodel.analysis.cluster import client_mapper

    with common.open_cluster(args) as client:
        yield client_mapper(client), len(client.scheduler_info()["workers"]) or args.workers


def check_derive_alone(args: argparse.Namespace) -> None:
    """Refuse, with ``--derive-amplitudes``, the options of an OMCT run it would ignore: the
    rule searches every test and frequency of the classical washout's commanded chain."""
    ignored = [option for option, given in (
        ("--frequencies", args.frequencies is not None), ("--tests", args.tests is not None),
        ("--amplitudes", args.amplitudes is not None), ("--regions", args.regions is not None),
        ("--scale", args.scale != 1.0), ("--algorithm", args.algorithm != "classical"),
        ("--json", args.json), ("--out", args.out is not None),
        ("--png", args.png is not None), ("--overwrite", args.overwrite)) if given]
    if ignored:
        raise ValueError(f"--derive-amplitudes: not with {', '.join(ignored)} (the rule "
                         "searches every test and frequency of the classical washout's "
                         "commanded chain)")


def run(args: argparse.Namespace) -> int:
    from hexamodel.cli.progress import ProgressBar
    from hexamodel.cueing import omct
    from hexamodel.model.washout_parameters import WashoutParameters

    if args.dashboard is not None and args.scheduler is None and args.workers == 1:
        raise ValueError("--dashboard: only with a local cluster of 2 or more workers "
                         "(--workers 1 runs in this process)")
    common.check_workers(args)
    if args.derive_amplitudes is not None:
        check_derive_alone(args)
    mpc = None
    if args.algorithm == "mpc":  # here, not in each worker process
        common.require("mpc", purpose="--algorithm mpc")
        import dataclasses

        from hexamodel.cueing.mpc_parameters import MpcParameters

        # every solve used (no budget), so the responses do not depend on the machine's load
        mpc = dataclasses.replace(common.read_mpc_file(args, MpcParameters(compiled=True)),
                                  budget=None)
    elif args.mpc is not None:
        raise ValueError("--mpc: only with --algorithm mpc")
    if args.scheduler is not None or args.workers > 1:
        where = (f"--scheduler {args.scheduler}" if args.scheduler is not None
                 else f"a local cluster of {args.workers} workers (--workers; --workers 1 "
                 "runs the OMCT in this process, without Dask)")
        common.require("dask", purpose=where)
    platform = load_config(args)
    parameters = (WashoutParameters() if args.config is None
                  else WashoutParameters.from_file(args.config))
    outputs = common.Outputs()
    if args.derive_amplitudes is not None:
        derived = outputs.file(args.derive_amplitudes, "--derive-amplitudes", suffixes=(".csv",))
        with outputs, runs_where(args) as (mapper, _), ProgressBar("amplitudes") as bar:
            table = omct.derive_amplitudes(platform, parameters, progress=bar, mapper=mapper)
            omct.write_amplitudes(derived, table,
                                  f"Computed for {args.config or 'Platform.default()'} and "
                                  f"its washout.")
        print(f"amplitudes: {args.derive_amplitudes}")
        return 0
    if not args.scale > 0:
        raise ValueError(f"--scale must be positive, got {args.scale}")
    for option, path in (("--amplitudes", args.amplitudes), ("--regions", args.regions)):
        if path is not None and not path.is_file():
            raise ValueError(f"{option}: no such file: {path}")
    amplitudes = omct.read_amplitudes(args.amplitudes) * args.scale
    regions = omct.read_regions(args.regions)
    options = omct.OmctOptions(chain=args.chain, algorithm=args.algorithm, mpc=mpc)
    frequencies = None if args.frequencies is None else tuple(args.frequencies)
    if frequencies is not None and not all(0 <= k < len(omct.FREQUENCIES)
                                           for k in frequencies):
        raise ValueError(f"--frequencies: indices 0 to 11, got {list(frequencies)}")
    if args.tests is not None and not set(args.tests) <= {test.number for test in omct.TESTS}:
        raise ValueError(f"--tests: numbers 1 to {len(omct.TESTS)}, got {args.tests}")
    for option, given in (("--frequencies", args.frequencies), ("--tests", args.tests)):
        repeated = sorted({value for value in given or () if given.count(value) > 1})
        if repeated:  # each ran once, without a word
            raise ValueError(f"{option}: {', '.join(map(str, repeated))} given more than once")
    report = None
    if args.out is not None:
        report = outputs.folder(args.out, "--out", overwrite=args.overwrite)
        common.require("fmu", "matplotlib", purpose="--out (omct.png)")
    png = outputs.file(args.png, "--png", suffixes=(".png",))
    if png is not None:
        common.require("fmu", "matplotlib", purpose="--png")
    with outputs:
        report_omct(args, platform, parameters, amplitudes, regions, options, frequencies,
                    report, png)
    if not args.json:
        for kind, path in (("report", args.out and args.out / "omct.html"),
                           ("png", args.png)):
            if path is not None:
                print(f"{kind}: {path}")
    return 0


def run_inputs(args: argparse.Namespace, parameters, options) -> dict:
    """What the OMCT was run with, for its JSON (``"inputs"``): the files given (None: the
    built-in default), the amplitudes' scale, the tests and frequencies asked for (None: all),
    and the washout's and, for the MPC, the MPC's parameters as used, so that two runs with
    different files can be told apart and either run again."""
    import dataclasses

    def plain(value):  # JSON: a tuple as a list, a non-finite number as null
        if isinstance(value, tuple):
            return [plain(item) for item in value]
        return None if isinstance(value, float) and not math.isfinite(value) else value

    def fields(instance) -> dict:
        return {item.name: plain(getattr(instance, item.name))
                for item in dataclasses.fields(instance)}

    return {"config": None if args.config is None else str(args.config),
            "mpc_file": None if args.mpc is None else str(args.mpc),
            "amplitudes": None if args.amplitudes is None else str(args.amplitudes),
            "scale": float(args.scale),
            "tests": None if args.tests is None else list(args.tests),
            "frequencies": None if args.frequencies is None else list(args.frequencies),
            "washout": fields(parameters),
            "mpc": None if options.mpc is None else fields(options.mpc)}


def report_omct(args: argparse.Namespace, platform, parameters, amplitudes, regions, options,
                frequencies, report: Path | None, png: Path | None = None) -> None:
    """Run the OMCT, print it, write the report into ``report`` and the Bode plots to
    ``png`` (both staged)."""
    from hexamodel.cli.progress import ProgressBar
    from hexamodel.cueing import omct

    with runs_where(args) as (mapper, workers), \
            ProgressBar(f"omct ({args.chain}, {args.algorithm})") as bar:
        result = omct.run_omct(platform, parameters, amplitudes, options, workers=workers,
                               progress=bar, frequencies=frequencies, mapper=mapper,
                               tests=None if args.tests is None else tuple(args.tests))
    data = dict(result.to_dict(), inputs=run_inputs(args, parameters, options))
    if args.json:
        print(json.dumps(data))
    else:
        print("\n".join(table_lines(result)))
    source = (str(args.amplitudes) if args.amplitudes else "the shipped table "
              "(this project's rule, not ICAO's)")
    title = (f"OMCT, {args.chain} chain, {args.algorithm} cueing | amplitudes x "
             f"{args.scale:g}: {source}")
    figure = None
    if report is not None or png is not None:
        from hexamodel.plotting.omct import omct_figure

        figure = omct_figure(result, regions, title=title.split(" | ")[0])
    if png is not None:
        figure.savefig(png, dpi=80)
    if report is not None:
        (report / "omct.json").write_text(json.dumps(data, indent=1), encoding="utf-8")
        write_csv(report / "omct.csv", result)
        figure.savefig(report / "omct.png", dpi=80)
        write_html(report / "omct.html", result, regions, title)
