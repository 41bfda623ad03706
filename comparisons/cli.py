"""`spamcv`: run scenes, benchmarks, comparisons, book figures and the hard stability cases from the command
line."""

from __future__ import annotations

import argparse
import contextlib
import inspect
import os
import signal
import sys
from pathlib import Path

from comparisons.figures import ALIASES, FIGURES, resolve
from comparisons.options import (EXIT_CODES, OptionError, Parser, bench_threads, json_file, memory_size,
                                 not_applicable, output_folder, positive_float, positive_int, threads)
from comparisons.outputs import Staged
from comparisons.rayleigh_benard.scaling import SIDES
from comparisons.solvers import SOLVERS
from comparisons.verify.flows import FLOWS
from comparisons.walls import WALLS
from spam.integrators import INTEGRATORS
from spam.remedies import REMEDIES, remedy_settings

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkOSOpenGLRenderWindow")


def _threads(n):
    if n:
        import numba

        numba.set_num_threads(n)


def cmd_run(args) -> int:
    from comparisons.report import markdown_table
    from comparisons.solvers import load_scene, solver_module

    if args.resume:
        scene, out, staged = resumed_run(args)
        module = solver_module(scene.solver)
        with staged as folder:
            result = module.run(scene, out_dir=folder, progress=not args.quiet, resume=True)
    elif not args.scene:
        raise OptionError("needs a SCENE to run, or --resume DIR")
    else:
        scene = load_scene(args.scene, args.set or [])
        out = output_folder(args.out or Path("runs") / Path(scene.path).stem, args.overwrite)
        _threads(args.threads)
        module = solver_module(scene.solver)
        with Staged(out) as tmp:
            result = module.run(scene, out_dir=tmp, progress=not args.quiet)
    rows = module.table(result) if hasattr(module, "table") else [
        {"quantity": k, "value": v} for k, v in result.final.items() if isinstance(v, (int, float))
    ]
    print(f"\n{scene.name} ({scene.solver}), {result.resolution}, wall {result.wall_seconds:.2f} s, "
          f"{result.provenance['threads']} threads")
    print(markdown_table(rows))
    print(f"\nwrote {out / 'result.json'}")
    return 0


def resumed_run(args):
    """(scene, out, Staged) of `spamcv run --resume DIR`: the scene recorded in the checkpointed run, at its thread
    count unless --threads says otherwise (the same count continues bit for bit)."""
    from comparisons.outputs import resumable
    from comparisons.solvers import load_scene, solver_module
    from spam.core.result import read_result

    if args.scene or args.set or args.out or args.overwrite:
        raise OptionError(f"option --resume = {args.resume!r} continues the run recorded there: give no SCENE, "
                          f"--set, --out or --overwrite")
    out = Path(args.resume)
    try:
        folder = resumable(out)
    except FileNotFoundError as exc:
        raise OptionError(f"option --resume = {args.resume!r}: {exc}") from None
    run = read_result(folder)
    scene = load_scene(run["provenance"]["scene"]["scene"])
    if "resume" not in inspect.signature(solver_module(scene.solver).run).parameters:
        raise OptionError(f"option --resume: solver {scene.solver!r} writes no checkpoints")
    import numba

    _threads(args.threads or min(run["provenance"]["threads"], numba.config.NUMBA_NUM_THREADS))
    print(f"resuming the run in {folder} from its checkpoint")
    return scene, out, Staged(out, tmp=folder) if folder != out else contextlib.nullcontext(out)


def cmd_scene(args) -> int:
    from comparisons.solvers import load_scene, solver_module
    from spam.core.scene import document

    if args.keys and args.scene:
        raise OptionError(f"option --keys lists the keys of solver {args.keys!r} and ignores the scene "
                          f"{args.scene!r}: give one of them")
    if not args.keys and not args.scene:
        raise OptionError("needs a SCENE to validate, or --keys SOLVER to list a solver's keys")
    if args.keys:
        for line in document(solver_module(args.keys).SCHEMA):
            print(line)
        return 0
    scene = load_scene(args.scene, args.set or [])
    import json

    print(json.dumps(scene.values.raw(), indent=1))
    return 0


def cmd_bench(args) -> int:
    from spam.core.paths import REPO

    json_file(args.json)
    sys.path.insert(0, str(REPO / "benchmarks"))
    import throughput

    return throughput.main(args)


def cmd_reproduce(args) -> int:
    from comparisons.figures import make
    from comparisons.report import markdown_table

    if args.list or not args.figure:
        for name, (_, doc) in sorted(FIGURES.items()):
            print(f"{name:12s} {doc}")
        for name, drawn_by in sorted(ALIASES.items()):
            print(f"{name:12s} drawn by {drawn_by}")
        return 0
    names = sorted(FIGURES) if args.figure == "all" else [resolve(args.figure)]
    outs = {name: Path(args.out or "runs") / f"reproduce-{name}" if args.figure == "all" else
            Path(args.out or Path("runs") / f"reproduce-{name}") for name in names}
    for out in outs.values():
        output_folder(out, args.overwrite)
    _threads(args.threads)
    for name, out in outs.items():
        with Staged(out) as tmp:
            entries = make(name, tmp, args.quick)
        print(f"\n{name}: {FIGURES[name][1]}")
        print(markdown_table(entries, ["name", "book", "ours", "relative_difference"]))
        print(f"wrote {out / 'summary.json'}")
    return 0


def cmd_stability(args) -> int:
    from comparisons.report import markdown_table
    from comparisons.stability import COLUMNS, stability_table

    _threads(args.threads)
    out = Path(args.out or Path("runs") / ("stability-quick" if args.quick else "stability"))
    print(markdown_table(stability_table(args.quick, out), COLUMNS))
    print(f"wrote {out / 'stability.csv'}, {out / 'stability.json'}")
    return 0


#: options of `spamcv compare` that only some problems use (the others take them as errors)
RB, SOLIDS = ("rayleigh-benard",), ("tension", "penetration")
COMPARE_OPTIONS = {"--N": RB, "--sweep": RB, "--walls": RB, "--remedy": RB, "--sides": RB, "--start-from": RB,
                   "--dt": RB, "--integrator": RB, "--T-floor": RB, "--grid": RB, "--json": RB, "--dx": SOLIDS, "--dt-dx": SOLIDS,
                   "--fe-element": SOLIDS, "--spam-set": SOLIDS, "--t-load": ("tension",),
                   "--speed": ("penetration",), "--threshold": ("penetration",), "--executor": RB + SOLIDS,
                   "--workers": RB + SOLIDS, "--scheduler": RB + SOLIDS}


def sweep_executor(args):
    """The executor of a sweep's runs (--executor, --workers, --scheduler, --threads), checked; an error where the
    command runs no sweep (--rescore)."""
    from comparisons.executors import executor_of

    given = [f for f in ("--executor", "--workers", "--scheduler") if getattr(args, f[2:]) is not None]
    if given and getattr(args, "rescore", False):
        raise OptionError(f"option {given[0]} runs the runs of a sweep; --rescore runs none (leave it out)")
    return executor_of(args.executor, args.workers, args.threads, args.scheduler)


def cmd_compare(args) -> int:
    from comparisons import rayleigh_benard as rb

    not_applicable(args, args.problem, COMPARE_OPTIONS)
    executor = sweep_executor(args)
    out = Path(args.out or Path("runs") / f"compare-{args.problem}")
    if args.rescore:
        if not (out / "comparison.json").is_file():
            raise OptionError(f"option --rescore: {str(out)!r} holds no comparison.json to rescore (give --out, the "
                              f"folder of a finished comparison)")
        _threads(args.threads)
        if args.problem in SOLIDS:
            from comparisons import solids

            solids.rescore(out)
        else:
            rb.rescore(out, progress=not args.quiet)
        return 0
    output_folder(out, args.overwrite)
    if args.problem in SOLIDS:
        return compare_solid(args, out, executor)
    json_file(args.json)
    if args.quick and args.sweep is not None:
        raise OptionError(f"option --sweep = {args.sweep!r} does not apply with --quick (N = 450 and 1250 at the "
                          f"given --h-dx); give --N and --h-dx, or leave out --quick")
    dt, walls, remedies = args.dt or 0.2, tuple(args.walls or ["dynamic"]), tuple(args.remedy or ["book"])
    sides, start = args.sides or "rigid", args.start_from or "grid"
    if args.quick:
        runs = [(N, h) for N in (args.N or [450, 1250]) for h in (args.h_dx or [3.0])]
        t_book = args.t_end or 100.0
    else:
        runs = rb.runs_of(args.sweep or "N", args.N, args.h_dx)
        t_book = args.t_end or (1000.0 if start == "grid" else 10000.0)
    cases = rb.cases_of(runs, walls, remedies, tuple(args.integrator or ["rk4"]))
    options = rb.Options(sides, start, dt, t_book, args.T_floor)
    for case in cases:  # every scene of the sweep validated before the grid runs
        case.scene(options)
    _threads(args.threads)
    staged = Staged(out, keep=("cache", "runs"))  # the grid reference cached by code version and the run store
    with staged as tmp:
        report = rb.compare(cases, options, args.grid or 100, tmp, args.json, progress=not args.quiet,
                            earlier=staged.left_over("runs"), executor=executor)
    print(f"moved the comparison into {out}")
    return _exit_code(report["rows"])


def _exit_code(rows) -> int:
    """3 when a run of the comparison blew up (its row says where and when), else 0."""
    return 3 if any(str(r.get("status", "")).startswith("blown") for r in rows) else 0


def cmd_verify(args) -> int:
    from comparisons.verify.sweep import verify

    executor = sweep_executor(args)
    out = output_folder(args.out or Path("runs") / ("verify-quick" if args.quick else "verify"), overwrite=True)
    _threads(args.threads)
    verify(tuple(args.flows), tuple(args.remedy), tuple(args.paths), args.quick, args.walls, out,
           progress=not args.quiet, executor=executor)
    return 0


def compare_solid(args, out: Path, executor=None) -> int:
    from comparisons import solids

    dxs = tuple(args.dx or ([2.0, 1.0] if args.quick else [2.0, 1.0, 0.5]))
    options = solids.Options(tuple(args.h_dx or [3.0]), args.dt_dx or 0.1, args.fe_element,
                             args.t_load or (500.0 if args.quick else 2000.0), args.speed or 0.5, args.t_end,
                             bool(args.threshold), tuple(args.spam_set or []))
    shared = solids.shared_load(args.problem, options.t_load, options.speed, options.end(args.problem))
    for dx in dxs:  # every particle scene validated before the finite elements run
        for h in options.h_dxs:
            solids.spam_scene(args.problem, dx, h, options.dt_dx, shared, extra=options.spam_set)
    _threads(args.threads)
    staged = Staged(out, keep=("runs",))
    with staged as tmp:
        report = solids.compare(args.problem, dxs, options, tmp, progress=not args.quiet,
                                earlier=staged.left_over("runs"), executor=executor)
    print(f"moved the comparison into {out}")
    return _exit_code(report["rows"])


def remedy(name: str) -> str:
    """argparse type of --remedy: a scheme of spam/remedies.py, or several joined by '+'."""
    try:
        remedy_settings(name)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return name


OVERWRITE = ("replace the earlier result in --out (its files are removed once the new one is complete; without "
             "this an --out that holds files is an error)")

MAX_MEMORY = ("refuse scenes whose estimated state (particles, fields, neighbour table) exceeds SIZE, e.g. 4G "
              "(default: the machine's available memory)")


def build_parser() -> argparse.ArgumentParser:
    """The command line: one sub-parser per subcommand, each built by its own function below."""
    from spam.core.result import code_version

    p = Parser(
        prog="spamcv",
        description="Cross-validation of smooth-particle (SPAM) and continuum solvers on the scenes of Hoover's book.",
        epilog="exit codes: " + "; ".join(f"{code} {meaning}" for code, meaning in EXIT_CODES.items()),
    )
    p.add_argument("--version", action="version", version=f"spamcv {code_version()}")
    sub = p.add_subparsers(dest="command", required=True)
    for add in (_run, _scene, _bench, _compare, _verify, _reproduce, _stability):
        add(sub)
    return p


def _run(sub) -> None:
    """`spamcv run`: one scene with its solver."""
    r = sub.add_parser("run", help="run one scene file with its solver",
                       description="Run SCENE.toml with the solver it names; write DIR/result.json and field files.")
    r.add_argument("scene", nargs="?", help="scene file (TOML) or the name of one in data/scenes/, for example "
                                            "book-5.9-periodic-shear-flow")
    r.add_argument("--resume", metavar="DIR",
                   help="continue the stopped run whose --out was DIR from its last checkpoint (DIR itself after an "
                        "interrupt, the partial folder beside it after a kill), in DIR")
    r.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scene key, validated like the file (repeatable), e.g. --set resolution.h=2.5")
    r.add_argument("--out", metavar="DIR", help="output folder (default runs/<scene name>)")
    r.add_argument("--overwrite", action="store_true", help=OVERWRITE)
    r.add_argument("--max-memory", type=memory_size, dest="max_memory", metavar="SIZE", help=MAX_MEMORY)
    r.add_argument("--threads", type=threads, default=0, help="numba threads (default: all cores)")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.set_defaults(func=cmd_run)


def _scene(sub) -> None:
    """`spamcv scene`: validate a scene, or list a solver's keys."""
    s = sub.add_parser("scene", help="validate a scene and print it, or list a solver's keys",
                       description="Validate SCENE.toml (with overrides) and print the typed values, "
                                   "or with --keys SOLVER list every key that solver accepts.")
    s.add_argument("scene", nargs="?", help="scene file, or the name of one in data/scenes/, to validate")
    s.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scene key (repeatable)")
    s.add_argument("--max-memory", type=memory_size, dest="max_memory", metavar="SIZE", help=MAX_MEMORY)
    s.add_argument("--keys", metavar="SOLVER", choices=list(SOLVERS),
                   help=f"list the keys of a solver: {', '.join(SOLVERS)} (without SCENE)")
    s.set_defaults(func=cmd_scene)


def _bench(sub) -> None:
    """`spamcv bench`: throughput benchmarks."""
    b = sub.add_parser("bench", help="throughput benchmarks (particle-updates/s, pairs/s, C ratio)",
                       description="Measure SPAM throughput on 2D lattices with h = 3 spacings, against a plain C "
                                   "loop compiled here with -O3, on 1 and 2 threads.")
    b.add_argument("--sizes", type=positive_int, nargs="+", default=[10_000, 100_000, 1_000_000],
                   help="particle numbers N (default 1e4 1e5 1e6)")
    b.add_argument("--threads", type=bench_threads, nargs="+", default=[1, 2], help="thread counts (default 1 2)")
    b.add_argument("--steps", type=positive_int, default=0, help="RK4 steps per timing (default: chosen from N)")
    b.add_argument("--quick", action="store_true", help="N = 1e4 only, fewer repeats")
    b.add_argument("--only", nargs="+", choices=["spam", "fd", "fe", "solids"],
                   help="run only these suites")
    b.add_argument("--json", metavar="PATH", help="also write the rows as JSON")
    b.set_defaults(func=cmd_bench)


def _compare(sub) -> None:
    """`spamcv compare`: SPAM against a continuum solver on one problem."""
    c = sub.add_parser("compare", help="SPAM against a continuum solver on one problem: error tables, orders, cost",
                       description="rayleigh-benard: run the grid (finite-difference) reference and SPAM at a list "
                                   "of N and h/dx on the book 5.10 problem (book scaling: unit spacing, H = "
                                   "sqrt(N/2), g = 1/H, nu = D_T = H/200), interpolate SPAM onto the grid and report "
                                   "KE, field and Nusselt errors, observed orders, wall time and throughput. "
                                   "tension, penetration: run the finite elements and SPAM at a list of particle "
                                   "spacings on one scene of book chapter 9 (same body, material, load and failure "
                                   "rules) and report the stress-strain curve, yield and failure strains and neck "
                                   "position, or the ball's residual speed, the plate deflection and perforation, "
                                   "with SPAM - FE differences, observed orders, wall time and throughput.")
    c.add_argument("problem", choices=["rayleigh-benard", "tension", "penetration"], help="the comparison to run")
    c.add_argument("--dx", type=positive_float, nargs="+",
                   help="tension/penetration: particle spacings (default 2 1 0.5; N = body area / dx^2)")
    c.add_argument("--h-dx", type=positive_float, nargs="+", dest="h_dx",
                   help="smoothing length h in particle spacings, one run per value (and N or spacing); "
                        "rayleigh-benard default: those of the sweep; tension/penetration default 3, book 9.7 and "
                        "9.13 (an h sweep: --dx 1 --h-dx 2 2.5 3 4)")
    c.add_argument("--dt-dx", type=positive_float, dest="dt_dx",
                   help="tension/penetration: SPAM time step per unit spacing (default 0.1)")
    c.add_argument("--fe-element", type=positive_float, nargs="+", dest="fe_element",
                   help="tension/penetration: FE element sizes, the finest is the reference (default: the FE "
                        "scene's, 1 and 0.5)")
    c.add_argument("--t-load", type=positive_float, dest="t_load",
                   help="tension: time over which the window load grows to its peak (default 2000; the book's "
                        "20000 costs ten times more; --quick 500)")
    c.add_argument("--speed", type=positive_float, help="penetration: ball speed (default 0.5, book 9.10)")
    c.add_argument("--spam-set", action="append", metavar="KEY=VALUE", dest="spam_set",
                   help="tension/penetration: override a key of the particle scene (repeatable), e.g. "
                        "--spam-set effects.artificial_stress.epsilon=0.1; an effect off: "
                        "effects.artificial_stress=false")
    c.add_argument("--threshold", action="store_const", const=True,
                   help="penetration: also bisect each method's perforation threshold speed on [0.25, 1]")
    _rayleigh_benard_options(c)
    c.add_argument("--out", metavar="DIR", help="output folder (default runs/compare-<problem>)")
    c.add_argument("--overwrite", action="store_true", help=OVERWRITE)
    c.add_argument("--max-memory", type=memory_size, dest="max_memory", metavar="SIZE", help=MAX_MEMORY)
    c.add_argument("--json", metavar="PATH", help="also write the rows, fits and work-precision table as JSON")
    c.add_argument("--threads", type=threads, default=0, help="numba threads (default: all cores)")
    _executor_options(c)
    c.add_argument("--rescore", action="store_true",
                   help="re-evaluate the errors of the finished runs in --out with the current code (no new runs)")
    c.add_argument("--quiet", action="store_true", help="no progress bars")
    c.set_defaults(func=cmd_compare)


def _rayleigh_benard_options(c) -> None:
    """The options of `compare rayleigh-benard`: the sweep, the particle scheme, the start and the grid."""
    c.add_argument("--N", type=positive_int, nargs="+", help="particle numbers (default: those of the sweep)")
    c.add_argument("--sweep", choices=["N", "h", "joint"],
                   help="N: N = 1250, 5000, 20000 at h/dx = 3; h: h/dx = 2, 2.5, 3, 4 at N = 5000; joint: N as in "
                        "the N sweep with h/dx = 3 (N/5000)^(1/4), neighbours ~ N^(1/2) (default N)")
    c.add_argument("--walls", nargs="+", choices=list(WALLS),
                   help="wall treatments of book Fig. 5.11 (default dynamic)")
    c.add_argument("--remedy", nargs="+", type=remedy,
                   help=f"rayleigh-benard: particle schemes against particle noise, {', '.join(REMEDIES)}, or "
                        f"several joined by '+' (spam/remedies.py; default book)")
    c.add_argument("--sides", choices=list(SIDES),
                   help="side boundaries, the same for SPAM and grid (default rigid: no-slip insulated)")
    c.add_argument("--start-from", choices=["grid", "rest"],
                   help="particles start from the grid's steady state (default) or from the book's initial rolls")
    c.add_argument("--t-end", type=positive_float,
                   help="run length; rayleigh-benard in book time units (H = 50), default 1000 from the grid, "
                        "10000 from rest; tension default 1.2 t_load; penetration default 160")
    c.add_argument("--dt", type=positive_float, help="SPAM time step (RK4; default 0.2, the scenes use 0.05)")
    c.add_argument("--integrator", nargs="+", choices=list(INTEGRATORS),
                   help="rayleigh-benard: SPAM time integrators, a row each (default rk4)")
    c.add_argument("--T-floor", type=float, dest="T_floor",
                   help="lowest image temperature at the floor and ceiling mirrors (default: none, the book's rule)")
    c.add_argument("--grid", type=positive_int, help="grid zones across the reference (default 100: 100 x 50)")
    c.add_argument("--quick", action="store_true",
                   help="rayleigh-benard: N = 450 and 1250 for 100 book time units; tension/penetration: dx = 2 and "
                        "1 (tension t_load 500); about a minute each")


def _executor_options(p) -> None:
    """--executor, --workers and --scheduler: where the independent runs of a sweep run (comparisons/executors.py)."""
    from comparisons.executors import EXECUTORS

    p.add_argument("--executor", choices=list(EXECUTORS),
                   help="run the sweep's runs one after another (serial, the default), on "
                        "--workers processes, or on Dask (a local cluster, or --scheduler); the same rows either "
                        "way, each run kept in the run store")
    p.add_argument("--workers", type=positive_int,
                   help="processes or dask: runs at a time (default: the cores / --threads); --workers x "
                        "--threads at most the machine's cores (--threads 0: the cores shared among the workers)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="dask: the scheduler of a running cluster (e.g. tcp://127.0.0.1:8786) instead of a local "
                        "one; its workers must see --out")


def _verify(sub) -> None:
    """`spamcv verify`: the verification flows of the SPAM fluid."""
    v = sub.add_parser("verify", help="verification flows of the SPAM fluid: errors, observed orders, cost",
                       description="Run the SPAM fluid on flows with known solutions (decaying shear wave, heat "
                                   "mode, sound wave, Couette and Poiseuille flow for every wall rule, the conducting "
                                   "rest state of book 5.10, the lid-driven cavity at Re = 100 against Ghia et al. "
                                   "1982) at three resolutions, at fixed h/dx and along the joint "
                                   "limit, per particle scheme; print the error and observed-order tables and write "
                                   "DIR/rows.csv, DIR/orders.csv, DIR/verify.json. Finished runs are kept in "
                                   "DIR/rows.jsonl and not run again.")
    v.add_argument("--flows", nargs="+", choices=list(FLOWS), default=list(FLOWS), help="flows (default all)")
    v.add_argument("--remedy", nargs="+", type=remedy, default=["book", "recommended"],
                   help=f"particle schemes, {', '.join(REMEDIES)}, or several joined by '+' (spam/remedies.py; "
                        f"default book recommended)")
    v.add_argument("--paths", nargs="+", choices=["fixed", "joint"], default=["fixed", "joint"],
                   help="fixed h/dx = 3, or the joint limit h/dx = 3 (n/n_first)^(1/3) (default both)")
    v.add_argument("--walls", nargs="+", choices=list(WALLS), default=None,
                   help="wall rules of the wall flows (default all: dynamic static fixed)")
    v.add_argument("--quick", action="store_true", help="coarse resolutions (n = 16, 24, 32 or 12, 18, 24), what CI runs")
    v.add_argument("--out", metavar="DIR", help="output folder (default runs/verify, runs/verify-quick)")
    v.add_argument("--threads", type=threads, default=0, help="numba threads (default: all cores)")
    _executor_options(v)
    v.add_argument("--quiet", action="store_true", help="no progress bar")
    v.set_defaults(func=cmd_verify)


def _reproduce(sub) -> None:
    """`spamcv reproduce`: a book figure."""
    f = sub.add_parser("reproduce", help="reproduce a book figure: PNGs, CSVs and summary.json",
                       description="Reproduce FIGURE; write PNGs, the CSV behind each, and DIR/summary.json listing "
                                   "every quantity compared with the book as {name, book, ours, relative_difference}.")
    f.add_argument("figure", nargs="?", choices=sorted(FIGURES) + sorted(ALIASES) + ["all"], metavar="FIGURE",
                   help="figure name (see --list), or 'all'")
    f.add_argument("--out", metavar="DIR", help="output folder (default runs/reproduce-<figure>; with 'all', "
                                                 "the parent of one folder per figure)")
    f.add_argument("--quick", action="store_true", help="coarser, shorter runs (for a smoke test)")
    f.add_argument("--overwrite", action="store_true", help=OVERWRITE)
    f.add_argument("--threads", type=threads, default=0, help="numba threads (default: all cores)")
    f.add_argument("--list", action="store_true", help="list the figures")
    f.set_defaults(func=cmd_reproduce)


def _stability(sub) -> None:
    """`spamcv stability`: the hard cases in one table."""
    s = sub.add_parser("stability", help="the hard cases of chapters 6-8: stable or not, conservation, cost",
                       description="Run the lattice-stability (book 6.11), tensile-instability (8.3), free-expansion "
                                   "(7.8, 8.4), Lyapunov (1.9, 6.8), long-run energy drift, fast MD (9.11) and FE "
                                   "(9.10) penetration cases; print one row per run (verdict beside "
                                   "the book's, time reached / asked, energy and momentum errors, dt, wall time, the "
                                   "measure behind the verdict) and write DIR/stability.csv and DIR/stability.json.")
    s.add_argument("--quick", action="store_true", help="the short CI variants (a few minutes)")
    s.add_argument("--out", metavar="DIR", help="output folder (default runs/stability, runs/stability-quick)")
    s.add_argument("--threads", type=threads, default=0, help="numba threads (default: all cores)")
    s.set_defaults(func=cmd_stability)


def main(argv=None) -> int:
    from spam.core.guards import set_memory_limit
    from spam.core.result import SimulationError
    from spam.core.result.driver import sigterm_interrupts
    from spam.core.result.provenance import record_command
    from spam.core.scene import SceneError

    argv = sys.argv[1:] if argv is None else list(argv)
    record_command(argv)
    args = build_parser().parse_args(argv)
    set_memory_limit(getattr(args, "max_memory", None))
    previous = signal.signal(signal.SIGTERM, sigterm_interrupts)
    try:
        return args.func(args)
    except OptionError as exc:
        print(f"spamcv {args.command}: {exc}", file=sys.stderr)
        return 2
    except SceneError as exc:
        print(f"spamcv: invalid scene: {exc}", file=sys.stderr)
        return 2
    except SimulationError as exc:
        print(f"spamcv: run stopped: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("spamcv: interrupted; the state reached and the series so far were written", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
