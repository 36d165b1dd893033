"""The ``coatgear`` command: run cases and sweeps through the workflow, check a config, show a result::

    coatgear run [CASE ...] [--rpm N | --mesh-frequency HZ] [--torque NM] [--coating-E GPA]
                 [--thickness UM] [--friction MU] [-j N] [--configfile PATH] [--dry-run]
    coatgear check [CONFIG | --configfile PATH]
    coatgear figures CASE [CASE ...] [--reference CASE] [--out DIR] [--configfile PATH]
    coatgear show CASE [CASE ...] [--reference CASE] [--format table|csv|json] [-o FILE] [--configfile PATH]
                  [--results DIR]
    coatgear sweep NAME [-j N] [--configfile PATH] [--dry-run]
    coatgear init DIR

``run`` and ``sweep`` plan the configuration first (every problem at once, exit 2), then
run Snakemake on the workflow (``./Snakefile`` in a clone of the repository, else the one that
ships inside the package) with the config and, for derived cases, a
generated overlay that adds them to ``cases``, asking only for the files of what was
named. Results land in the same content-addressed store as ``snakemake -j2 all``: a case
computed here is not computed again there, and the other way round. A derived case is
named ``<case>@<value><unit>,…`` (``soft@3000rpm``, ``uncoated@2000Hz,100Nm``);
such a name is also accepted wherever a CASE is. ``init`` writes a starter project (a config
with the paper's cases, its key reference and a README) into a new folder.

Exit codes: 0 success, 1 the run failed (or ``show``: not computed yet, or corrupted), 2 usage or
configuration error.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2
DEFAULT_CONFIG = "config/config.yaml"
CASE_FILES = ("stiffness", "response", "periods", "steady", "poincare", "spectrum", "metrics")
FIGURE_FORMATS = ("png", "svg")


class UsageError(Exception):
    """A problem with the command line or the configuration: one or more lines, exit 2."""


def _say(text: str) -> None:
    print(f"coatgear: {text}", file=sys.stderr)


def config_problems(exc: Exception, where: str) -> list[str]:
    """One line per problem of a ConfigError, each naming the config file."""
    lines = [ln.strip() for ln in str(exc).splitlines()]
    lines = [ln for ln in lines if ln and ln != "invalid configuration:"]
    return [ln if ln.startswith(where) else f"{where}: {ln}" for ln in lines]


def _load(path: str) -> dict:
    """The config as written (duplicate keys refused); UsageError naming the file."""
    from .api import load_raw_config
    from .config import ConfigError

    if not Path(path).exists():
        hint = "; `coatgear init DIR` writes a starter project (then cd DIR)" if path == DEFAULT_CONFIG else ""
        raise UsageError(f"{path}: no such configuration file{hint}")
    try:
        return load_raw_config(path)[0]
    except ConfigError as exc:
        raise UsageError("\n".join(config_problems(exc, path))) from None


def _plan(cfg: dict, where: str):
    """The whole workflow plan of *cfg*; UsageError with every problem."""
    from .config import ConfigError, plan_workflow, validate_config

    try:
        return plan_workflow(validate_config(cfg), Path.cwd())
    except ConfigError as exc:
        raise UsageError("\n".join(config_problems(exc, where))) from None


#: the installed package's folder: the workflow ships in it (docs/architecture.md, "Where the workflow lives")
PACKAGE_DIR = Path(__file__).resolve().parent


def packaged_snakefile() -> Path:
    """The Snakefile that ships inside the package (``coatgear/Snakefile``, with ``coatgear/workflow/``:
    rules, scripts, envs, report captions, and ``coatgear/profiles/default``): what runs where the
    working directory has no Snakefile of its own."""
    return PACKAGE_DIR / "Snakefile"


def find_snakefile(given: str | None) -> Path:
    """The workflow: --snakefile, else ./Snakefile (a clone of the repository), else the packaged one."""
    candidates = [Path(given)] if given else [Path("Snakefile"), packaged_snakefile()]
    for c in candidates:
        if c.is_file():
            return c.resolve()
    raise UsageError(f"no Snakefile at {', '.join(map(str, candidates))}; give --snakefile PATH")


def run_snakemake(args, config_path: str, overlay: dict | None, targets: list[str]) -> int:
    """Snakemake on *targets* with the config (and an overlay of derived cases); its exit code."""
    import yaml

    # targets before --configfile, which takes every word up to the next option
    cmd = [sys.executable, "-m", "snakemake", "-s", str(find_snakefile(args.snakefile)), "-j", str(args.jobs), *targets]
    with tempfile.TemporaryDirectory(prefix="coatgear-overlay-") as tmp:
        files = [config_path]
        if overlay:
            files.append(str(Path(tmp) / "overlay.yaml"))
            Path(files[-1]).write_text(yaml.safe_dump(overlay, sort_keys=True))
        cmd += ["--configfile", *files]
        if Path(config_path).resolve() != Path(DEFAULT_CONFIG).resolve():
            cmd.append("--replace-workflow-config")  # the given config alone, not merged over config/config.yaml
        if args.dry_run:
            cmd.append("-n")
        cmd += list(args.snakemake_args or ())
        if args.verbose:
            _say(" ".join(cmd))
        # a plan, or everything Snakemake says (--verbose), as it says it; else one line per job
        return execute(cmd, filtered=not (args.verbose or args.dry_run))


def execute(cmd: list[str], filtered: bool) -> int:
    """Run Snakemake; with ``filtered`` its console through :func:`console_lines`. Its exit code."""
    if not filtered:
        return subprocess.call(cmd)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1)
    for line in console_lines(proc.stdout):
        _say(line)
    return proc.wait()


#: Snakemake's bookkeeping lines, which `coatgear run` and `sweep` do not repeat (the job lines and
#: anything else — warnings, errors — pass; --verbose shows everything).
_NOISE = re.compile(r"^(Using workflow specific profile|Assuming unrestricted shared filesystem|Building DAG of jobs|"
                    r"Using shell:|Provided cores:|Rules claiming more threads|Conda environments:|Job stats:|"
                    r"job +count|-+ +-+|\w+ +\d+$|total +\d+$|Select jobs to execute|Execute \d+ jobs|"
                    r"\[\w{3} \w{3} +\d+ [\d:]+ \d{4}\]$|Finished jobid:|\d+ of \d+ steps|Complete log\(s\):|"
                    r"Elapsed time:|Reason:|localrule |host: |Singularity containers:|Config file .* is extended by|\s*$)")
_JOB = re.compile(r"^(?:local)?[Jj]ob (\d+): (.*)$")
MAX_LINE = 200


def console_lines(lines):
    """Snakemake's console, one line per job: ``[i] what it computes`` (the rules' messages, in words), each
    at most :data:`MAX_LINE` characters, then one line with the total; other lines (warnings, errors) pass."""
    import time

    start, n_jobs = time.monotonic(), 0
    for raw in lines:
        line = raw.rstrip("\n")
        job = _JOB.match(line)
        if job:
            n_jobs += 1
            text = f"[{n_jobs}] {job.group(2)}"
        elif line.startswith("Nothing to be done"):
            text = "nothing to compute: every output is up to date"
        elif _NOISE.match(line):
            continue
        else:
            text = line
        yield text if len(text) <= MAX_LINE else text[:MAX_LINE - 1] + "…"
    if n_jobs:
        yield f"{n_jobs} job{'s' if n_jobs != 1 else ''} in {time.monotonic() - start:.1f} s"


# --------------------------------------------------------------------------- run
def _overrides(args) -> dict:
    return {"rpm": args.rpm, "mesh_frequency_Hz": args.mesh_frequency, "torque_Nm": args.torque,
            "coating_E_GPa": args.coating_E, "thickness_um": args.thickness, "friction_coefficient": args.friction,
            "friction_model": args.friction_model, "viscosity_mPa_s": args.viscosity_mPa_s,
            "roughness_um": args.roughness_um}


#: The config key each option of `coatgear run` sets in the case it derives.
OPTION_OF_KEY = {"coating.thickness_um": "--thickness", "coating.E_GPa": "--coating-E",
                 "operating.torque_pinion_Nm": "--torque", "operating.speed_pinion_rpm": "--rpm",
                 "operating.mesh_frequency_Hz": "--mesh-frequency", "dynamics.friction_coefficient": "--friction",
                 "dynamics.friction.model": "--friction-model",
                 "dynamics.friction.lubricant.viscosity_mPa_s": "--viscosity-mPa-s",
                 "dynamics.friction.roughness_um": "--roughness-um"}


def _named_by_option(line: str, config: str, derived: dict) -> str:
    """A plan problem of a derived case's key, named by the option that set it:
    ``run: --thickness 150 (case soft@150um): …`` rather than ``cases.soft@150um.coating.thickness_um=150: …``."""
    for name in derived:
        for key, option in OPTION_OF_KEY.items():
            head = f"{config}: cases.{name}.{key}"
            if not line.startswith(head):
                continue
            rest = line[len(head):]
            if rest.startswith("=") and ": " in rest:
                value, message = rest[1:].split(": ", 1)
                return f"run: {option} {value} (case {name}): {message}"
            return f"run: {option} (case {name}){rest}"
    return line


def cmd_run(args) -> int:
    from .api import derive_case
    from .config import ConfigError

    cfg = _load(args.configfile)
    configured = cfg.get("cases") or {}
    names, derived, problems = [], {}, []
    for case in args.cases or sorted(configured):
        try:
            name, entry = derive_case(cfg, case, **_overrides(args))
        except ConfigError as exc:
            problems += config_problems(exc, args.configfile)
            continue
        if name not in configured:  # a configured case (or a derived name with no change) is built as it is
            derived[name] = entry
        names.append(name)
    if problems:
        raise UsageError("\n".join(problems))
    overlay = {"cases": derived} if derived else None
    full = dict(cfg, cases={**configured, **derived})
    try:
        plan = _plan(full, args.configfile)
    except UsageError as exc:  # a derived case's value is the option the user gave, not a config key
        raise UsageError("\n".join(_named_by_option(ln, args.configfile, derived) for ln in str(exc).splitlines())) \
            from None
    for name in names:
        p = plan.cases[name]
        _say(f"{name}: {p.label} -> stiffness {p.stiffness_key}, dynamics {p.dynamics_key}, analysis {p.analysis_key}")
    targets = [f"results/cases/{n}/{w}.parquet" for n in dict.fromkeys(names) for w in CASE_FILES]
    rc = run_snakemake(args, args.configfile, overlay, targets)
    if rc == 0 and not args.dry_run:
        _say(f"done; see `coatgear show {names[0]}{_config_option(args.configfile)}`"
             + (" (and the others)" if len(names) > 1 else ""))
    return EXIT_OK if rc == 0 else EXIT_FAILED


def _config_option(configfile: str) -> str:
    """`` --configfile PATH`` for a hint the user can paste, or nothing for the default config."""
    import shlex

    return "" if os.path.normpath(configfile) == os.path.normpath(DEFAULT_CONFIG) else \
        f" --configfile {shlex.quote(configfile)}"


# --------------------------------------------------------------------------- sweep
def sweep_targets(plan, name: str) -> list[str]:
    """The labelled tables and figures of one sweep (brute-force or continuation), and the coating stresses of its
    points where it has them (docs/stresses.md; their figure is drawn with its section's other stress figures)."""
    from .figures.catalog import sweep_figures
    from .figures.catalog_stresses import sweep_has_stresses

    for section in ("sweeps", "sweeps_full"):
        sp = plan.sweeps[section]
        if name in sp.specs:
            spec, tables = sp.specs[name], ("points", "poincare")
        elif name in sp.continuation:
            spec, tables = sp.continuation[name], ("branches", "bifurcations")
        else:
            continue
        out = [f"results/sweeps/{name}/{t}.parquet" for t in tables]
        if name in sp.specs and sweep_has_stresses(spec) and not any(plan.cases[c].ingested for c in spec["cases"]):
            out.append(f"results/sweeps/{name}/stresses.parquet")
        return out + [f"results/figures/{stem}.{ext}" for _, stem, _ in sweep_figures(name, spec)
                      for ext in FIGURE_FORMATS]
    known = sorted(n for sp in plan.sweeps.values() for n in (*sp.specs, *sp.continuation))
    raise UsageError(f"sweeps: no sweep named {name!r} in sweeps or sweeps_full (sweeps: {', '.join(known) or 'none'})")


def cmd_sweep(args) -> int:
    plan = _plan(_load(args.configfile), args.configfile)
    targets = sweep_targets(plan, args.name)
    rc = run_snakemake(args, args.configfile, None, targets)
    return EXIT_OK if rc == 0 else EXIT_FAILED


# --------------------------------------------------------------------------- check
def cmd_check(args) -> int:
    if args.configfile is not None and args.config is not None and args.configfile != args.config:
        raise UsageError(f"check: two configurations given ({args.config} and --configfile {args.configfile}); "
                         "give one")
    args.config = args.configfile or args.config or DEFAULT_CONFIG
    plan = _plan(_load(args.config), args.config)
    for w in plan.warnings:
        _say(f"warning: {args.config}: {w}")
    sweeps = {s: len(plan.sweeps[s].specs) + len(plan.sweeps[s].continuation) for s in ("sweeps", "sweeps_full")}
    print(f"{args.config}: valid; {len(plan.cases)} cases ({', '.join(plan.cases)}), {sweeps['sweeps']} sweeps, "
          f"{sweeps['sweeps_full']} full-size sweeps")
    return EXIT_OK


# --------------------------------------------------------------------------- show
def _computed_case(case: str, cfg: dict, args, products=("metrics", "stiffness")):
    """(plan, paths of ``products``) of one computed case; UsageError on a config problem, _NotShown when
    a product is not computed or fails its integrity check."""
    from . import io
    from .api import plan_single
    from .config import ConfigError
    from .stages.store import store_file

    try:
        plan = plan_single(cfg, case)
    except ConfigError as exc:
        raise UsageError("\n".join(config_problems(exc, args.configfile))) from None
    paths = [store_file(args.results, plan, w) for w in products]
    rerun = f"coatgear run {case}{_config_option(args.configfile)}"
    missing = [p for p in paths if not p.is_file()]
    if missing:
        raise _NotShown(f"case {case!r} is not computed yet with this config and code (no {missing[0]}); "
                        f"run: {rerun}")
    for path in paths:  # only verified files are read: a corrupted one is named, not parsed
        problem = io.integrity_problem(path)
        if problem:
            raise _NotShown(f"case {case!r}: {path} {problem}; it is not shown. Recompute it: {rerun} (the workflow "
                            f"sets the untrusted file aside in results/quarantine/ first)")
    return plan, paths


def _read_case(case: str, cfg: dict, args):
    """(plan, metrics, stiffness) of one computed case (:func:`_computed_case`)."""
    from . import io

    plan, (metrics, stiffness) = _computed_case(case, cfg, args)
    return plan, io.read_table(metrics)[0], io.read_table(stiffness)[0]


class _NotShown(Exception):
    """A case `show` cannot print (not computed, or a corrupted table): exit 1 with the message."""


def cmd_show(args) -> int:
    from .api import comparison_table, engineering_summary, format_comparison, format_summary

    cfg = _load(args.configfile)
    cases = list(dict.fromkeys(args.case))  # a case named twice is shown once
    reference = args.reference or cases[0]
    if reference not in cases:
        raise UsageError(f"--reference {reference}: not among the cases shown ({', '.join(cases)})")
    try:
        read = {case: _read_case(case, cfg, args) for case in cases}
    except _NotShown as exc:
        _say(str(exc))
        return EXIT_FAILED
    rows = {case: engineering_summary(m, k, plan.resolved) for case, (plan, m, k) in read.items()}
    if args.format == "table" and len(cases) == 1:
        plan, m, _ = read[cases[0]]
        text = (format_summary(rows[cases[0]], f"{cases[0]}: {plan.label}",
                               str(m["delta_periodicity"].iloc[0]) if "delta_periodicity" in m else None)
                + f"\n  (analysis key {plan.analysis_key}; tables in "
                  f"{Path(args.results) / 'store' / 'analysis' / plan.analysis_key})")
    else:
        table = comparison_table(rows, reference)
        if args.format == "table":
            text = format_comparison(table, reference, {c: read[c][0].label for c in cases})
        elif args.format == "csv":
            text = table.to_csv(index=False, float_format="%.17g").rstrip("\n")
        else:
            import json

            text = json.dumps({"reference": reference,
                               "cases": {c: {"label": read[c][0].label, "analysis_key": read[c][0].analysis_key}
                                         for c in cases},
                               "rows": json.loads(table.to_json(orient="records", double_precision=15))}, indent=1)
    if args.output:
        out = Path(args.output)
        tmp = out.with_name(f".{out.name}.tmp")
        tmp.write_text(text + "\n", encoding="utf-8")
        tmp.replace(out)  # whole or not at all
        _say(f"wrote {out}")
    else:
        print(text)
    return EXIT_OK


# --------------------------------------------------------------------------- figures
def cmd_figures(args) -> int:
    from .stages.figures import FIGURE_PRODUCTS, run_compare_figures

    cfg = _load(args.configfile)
    cases = list(dict.fromkeys(args.case))
    reference = args.reference or cases[0]
    if reference not in cases:
        raise UsageError(f"--reference {reference}: not among the cases drawn ({', '.join(cases)})")
    try:
        plans = {c: _computed_case(c, cfg, args, FIGURE_PRODUCTS)[0] for c in cases}
    except _NotShown as exc:
        _say(str(exc))
        return EXIT_FAILED
    out = Path(args.out)
    paths = run_compare_figures(plans, reference, args.results, out)
    _say(f"{len(paths)} files of {len(cases)} cases in {out}/ (differences from {reference})")
    return EXIT_OK


# --------------------------------------------------------------------------- init
#: the files `coatgear init DIR` writes, relative to DIR
INIT_FILES = ("config/config.yaml", "config/README.md", "README.md")

INIT_README = """\
# A coatgear project

`config/config.yaml` holds the paper's coated spur-gear pair (Xiao et al., Coatings 2020,
Tables 1-3), its three coating cases (`soft`, 105 GPa; `uncoated`, 210 GPa, the reference;
`stiff`, 420 GPa), two small sweeps, and a commented example of a case of your own.
`config/README.md` documents every key, with its unit and range.

```bash
coatgear check                  # validate config/config.yaml: every problem, one line each
coatgear run soft               # stiffness, 6-DOF simulation and analysis of one case
coatgear show soft              # its summary in engineering units
coatgear run soft --rpm 3000    # a case derived from soft: soft@3000rpm
coatgear sweep speed            # one sweep, with its figures
```

Results go to `results/` (`results/cases/<case>/*.parquet`), under content keys: a case is
computed once for one state of its parameters and of the code. Every case, sweep, figure
and the HTML report (`results/report.html`) come from the whole workflow, which ships
inside the coatgear package:

```bash
snakemake -j2 all --snakefile {snakefile}
```

Written by `coatgear init` of coatgear {version}.
"""


def cmd_init(args) -> int:
    from ._version import __version__
    from .config.reference import reference_markdown

    root = Path(args.dir)
    if root.exists() and not root.is_dir():
        raise UsageError(f"init: {root} exists and is not a directory")
    existing = [str(root / f) for f in INIT_FILES if os.path.lexists(root / f)]
    if existing:
        raise UsageError(f"init: {', '.join(existing)} already exist{'s' if len(existing) == 1 else ''}; "
                         f"nothing written (coatgear init never overwrites: choose a new DIR or move them away)")
    snakefile = packaged_snakefile()
    texts = {"config/config.yaml": (PACKAGE_DIR / "config" / "config.yaml").read_text(encoding="utf-8"),
             "config/README.md": reference_markdown(),
             "README.md": INIT_README.format(snakefile=snakefile, version=__version__)}
    for rel in INIT_FILES:
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "x", encoding="utf-8") as fh:  # "x": a file that appeared meanwhile is not overwritten
            fh.write(texts[rel])
    import shlex

    print(f"coatgear: wrote {', '.join(str(root / f) for f in INIT_FILES)}\n"
          f"next:\n"
          f"  cd {shlex.quote(str(root))}\n"
          f"  coatgear run soft      # one case: stiffness, simulation, analysis\n"
          f"  coatgear show soft     # its summary\n"
          f"  snakemake -j2 all --snakefile {shlex.quote(str(snakefile))}   # everything, with the "
          f"figures and the report")
    return EXIT_OK


# --------------------------------------------------------------------------- parser
def _finite(text: str) -> float:
    """A finite number (NaN and infinities refused here, not at job time)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


def _positive(text: str) -> float:
    value = _finite(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be positive")
    return value


def _jobs(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive number of jobs")
    return int(text)


def _store_options(p: argparse.ArgumentParser) -> None:
    """The options of the commands that read computed cases from the store (show, figures)."""
    p.add_argument("--configfile", default=DEFAULT_CONFIG, metavar="PATH",
                   help="the configuration (default: %(default)s)")
    p.add_argument("--results", default="results", metavar="DIR", help="the results folder (default: %(default)s)")


def _workflow_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("-j", "--jobs", type=_jobs, default=max(1, min(2, os.cpu_count() or 1)),
                   help="parallel jobs (default: %(default)s)")
    p.add_argument("--configfile", default=DEFAULT_CONFIG, metavar="PATH",
                   help="the configuration (default: %(default)s)")
    p.add_argument("-n", "--dry-run", action="store_true", help="list the jobs that would run, run none")
    p.add_argument("--snakefile", metavar="PATH",
                   help="the workflow (default: ./Snakefile, else the one installed with coatgear)")
    p.add_argument("-v", "--verbose", action="store_true", help="print the Snakemake command")
    p.add_argument("--snakemake-args", nargs=argparse.REMAINDER, metavar="...",
                   help="everything after this is passed to Snakemake as it is (e.g. --keep-going)")


class _Parser(argparse.ArgumentParser):
    """argparse with a command-line error in one line (the usage is what ``--help`` is for); exit 2."""

    def error(self, message: str):
        self.exit(EXIT_USAGE, f"coatgear: {self.prog.removeprefix('coatgear').strip() or 'usage'}: {message} "
                              f"(see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    from ._version import __version__

    parser = _Parser(
        prog="coatgear", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Coated spur-gear pairs: mesh stiffness -> 6-DOF nonlinear dynamics -> metrics, figures, report "
                    "(Xiao et al., Coatings 2020).",
        epilog="Exit codes: 0 success, 1 run failed (show: not computed yet, or corrupted), 2 usage or configuration error.\n"
               "Examples:\n"
               "  coatgear check\n"
               "  coatgear run soft --rpm 3000 --torque 100\n"
               "  coatgear show soft@3000rpm,100Nm\n"
               "  coatgear sweep speed -j2\n"
               "  coatgear init my-study")
    parser.add_argument("--version", action="version", version=f"coatgear {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    run = sub.add_parser(
        "run", help="compute cases (or cases derived from them) through the workflow",
        description="Compute the stiffness, simulation and analysis of the named cases through Snakemake "
                    "(results/cases/<case>/*.parquet), sharing the content-addressed store with "
                    "`snakemake -j2 all`. With an override option each named case is derived: "
                    "`coatgear run soft --rpm 3000` computes the case soft@3000rpm (soft at 3000 rpm, its brake "
                    "torque balanced); its name works with `show` and as a CASE again. Figures and the report "
                    "are not redrawn (run `snakemake -j2 all` for them).",
        epilog="Derived names: <case>@<value><unit>,... with units rpm, Hz (mesh frequency), Nm (pinion torque), "
               "GPa (coating modulus), um (coating thickness), mu (friction coefficient), then the friction model's "
               "name, mPas (viscosity) and umrough (roughness), in that order: soft@3000rpm,100Nm, stiff@0.04mu, "
               "stiff@xu2007,23.2mPas,0.4umrough.")
    run.add_argument("cases", nargs="*", metavar="CASE", help="configured or derived cases (default: every case)")
    speed = run.add_mutually_exclusive_group()
    speed.add_argument("--rpm", type=_positive, metavar="N", help="pinion speed, rev/min")
    speed.add_argument("--mesh-frequency", type=_positive, metavar="HZ", help="mesh frequency f_m = z_p n_p/60, Hz")
    run.add_argument("--torque", type=_positive, metavar="NM", help="pinion (drive) torque, N m; T_g = T_p z_g/z_p")
    run.add_argument("--coating-E", type=_positive, metavar="GPA", help="coating Young's modulus, GPa")
    run.add_argument("--thickness", type=_finite, metavar="UM", help="coating thickness, um (0: uncoated)")
    run.add_argument("--friction", type=_finite, metavar="MU",
                     help="constant Coulomb friction coefficient mu of every tooth pair "
                          "(dynamics.friction_coefficient; 0: frictionless)")
    run.add_argument("--friction-model", choices=("constant", "benedict_kelley", "xu2007"), metavar="MODEL",
                     help="friction model of every tooth pair (dynamics.friction.model): constant, benedict_kelley "
                          "(Benedict & Kelley 1961) or xu2007 (Xu et al. 2007); the lubricated ones take the "
                          "lubricant and roughness from the case's dynamics.friction, or from the two options below")
    run.add_argument("--viscosity-mPa-s", type=_positive, metavar="MPAS",
                     help="lubricant dynamic viscosity at the operating temperature, mPa s "
                          "(dynamics.friction.lubricant.viscosity_mPa_s)")
    run.add_argument("--roughness-um", type=_positive, metavar="UM",
                     help="flank surface roughness, um (dynamics.friction.roughness_um)")
    _workflow_options(run)
    run.set_defaults(func=cmd_run)

    sweep = sub.add_parser("sweep", help="run one sweep of `sweeps` or `sweeps_full`",
                           description="Run one sweep (brute-force or continuation) of the config's `sweeps` or "
                                       "`sweeps_full` through Snakemake: its labelled tables under "
                                       "results/sweeps/<name>/ and its figures.")
    sweep.add_argument("name", metavar="NAME", help="the sweep's name")
    _workflow_options(sweep)
    sweep.set_defaults(func=cmd_sweep)

    check = sub.add_parser("check", help="validate a configuration and list every problem",
                           description="Validate a configuration as the workflow plans it (schema, duplicate keys, "
                                       "geometry, operating limits, stiffness tables, sweeps, budgets) and print "
                                       "every problem, one line each with its config path and value. Exit 2 if any.")
    check.add_argument("config", nargs="?", default=None, metavar="CONFIG",
                       help=f"the configuration file (default: {DEFAULT_CONFIG}); or --configfile, as the other "
                            "commands take it")
    check.add_argument("--configfile", default=None, metavar="PATH", help="the configuration file, as CONFIG")
    check.set_defaults(func=cmd_check)

    show = sub.add_parser("show", help="print a computed case in engineering units",
                          description="Print one computed case's summary in engineering units (rpm, kHz, N m, "
                                      "µm, N, N/µm, %%) from the results store. The case is looked up by its "
                                      "content key, so what is shown is the result of the present config and "
                                      "code; exit 1 if it is not computed yet.")
    show.add_argument("case", metavar="CASE", nargs="+",
                      help="configured or derived cases (soft, soft@3000rpm); several are shown side by side with "
                           "their change against the first (or --reference) in %%")
    show.add_argument("--reference", metavar="CASE", default=None,
                      help="the case the changes are against (default: the first CASE)")
    show.add_argument("--format", choices=("table", "csv", "json"), default="table",
                      help="table (text, default), csv or json (every value at full precision with its "
                           "uncertainty and change)")
    show.add_argument("--output", "-o", metavar="FILE", default=None, help="write to FILE instead of stdout")
    _store_options(show)
    show.set_defaults(func=cmd_show)

    figs = sub.add_parser("figures", help="draw the case figures (Figs. 5-14) of just these computed cases",
                          description="Draws the paper's case figures (Figs. 5-14) for the computed cases given, "
                                      "from results/store/, into --out: nothing is computed (run the cases first).")
    figs.add_argument("case", metavar="CASE", nargs="+", help="configured or derived cases (soft, soft@3000rpm)")
    figs.add_argument("--reference", metavar="CASE", default=None,
                      help="the case the difference panels and bars are against, if no case is uncoated "
                           "(default: the first CASE)")
    figs.add_argument("--out", default="results/compare", metavar="DIR", help="where the figures go (default: "
                                                                              "%(default)s)")
    _store_options(figs)
    figs.set_defaults(func=cmd_figures)

    init = sub.add_parser("init", help="start a project: a config with the paper's cases, and a README",
                          description="Write a starter project into DIR (created if missing): config/config.yaml "
                                      "(the paper's pair and its three coating cases, the small sweeps and a "
                                      "commented example case), config/README.md (every key) and README.md. "
                                      "Nothing is overwritten: if any of these files exists, nothing is written "
                                      "(exit 2). The workflow itself ships inside the package, so `coatgear run`, "
                                      "`sweep`, `check` and `show` work in DIR with no clone of the repository.")
    init.add_argument("dir", metavar="DIR", help="the project folder")
    init.set_defaults(func=cmd_init)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except UsageError as exc:
        for line in str(exc).splitlines():
            _say(line)
        return EXIT_USAGE
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
