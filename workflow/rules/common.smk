# What the rule files share. The plan (validated config, content key of every stage), its
# constants, the wildcard constraints, canonical job params and the report-entry helpers; each
# rule file's own helpers sit beside it in <name>_common.smk, included just before it (the linter
# wants rules and functions in separate files). Everything is resolved once, by coatgear.config.
import os
import re
import sys
from pathlib import Path

from coatgear.config import ConfigError, plan_workflow, read_yaml, validate_config
from coatgear.config.codehash import source_hash
from coatgear.figures.catalog import FIGURE_FORMATS, sweep_figures
from coatgear.io import canonical_json
from coatgear.stages.job import Annotation
from coatgear.stages.snakemake_params import compare_params_without_pandas

compare_params_without_pandas()  # a no-op rerun need not import pandas to compare job params


def _plan():
    for path in workflow.configfiles:  # Snakemake's own loader keeps the last of a duplicated key
        read_yaml(path)
    # stiffness-table paths are relative to the working directory
    return plan_workflow(validate_config(config), Path.cwd())


try:
    PLAN = _plan()
except ConfigError as exc:
    sys.stderr.write(f"coatgear: {exc}\n")
    sys.exit(1)
for _warning in PLAN.warnings:
    sys.stderr.write(f"coatgear: warning: {_warning}\n")

CASES = PLAN.cases
SWEEPS = PLAN.sweeps["sweeps"]
SWEEPS_FULL = PLAN.sweeps["sweeps_full"]
ALL_SWEEP_SPECS = {**SWEEPS.specs, **SWEEPS_FULL.specs}
CONT_SPECS = {**SWEEPS.continuation, **SWEEPS_FULL.continuation}  # continuation sweeps: name -> spec with defaults


wildcard_constraints:
    skey="[0-9a-f]{20}",
    dkey="[0-9a-f]{20}",
    akey="[0-9a-f]{20}",
    bkey="[0-9a-f]{20}",
    ckey="[0-9a-f]{20}",
    # names may hold '.', which a pattern must match literally (re.escape)
    case="|".join(re.escape(n) for n in CASES),
    sweep="|".join(re.escape(n) for n in sorted(ALL_SWEEP_SPECS)) or "no-sweeps",
    csweep="|".join(re.escape(n) for n in sorted(CONT_SPECS)) or "no-continuation-sweeps",


def canonical(value):
    """Job params as canonical (key-sorted) JSON: the config's key order never reruns a job."""
    return canonical_json(value)


def names_of(key):
    """The cases sharing a stage key, as a param that does not rerun the job when it changes."""
    return Annotation(PLAN.names_by_key.get(key, key))


# Report entries (snakemake --report): every figure (PNG and SVG) and table with its caption,
# workflow/report/<group>/<name>.rst, read relative to the rule file that calls these.
def report_figure(path, group, name, title, category, subcategory):
    """A figure output marked for the report, with the caption of its kind and its title as a label."""
    return report(
        path,
        caption=f"../report/{group}/{name}.rst",
        category=category,
        subcategory=subcategory,
        labels={"name": title, "format": Path(path).suffix[1:].upper()},
    )


def report_table(path, name, category, subcategory, title):
    """A Parquet table marked for the report, with its caption (workflow/report/tables/<name>.rst)."""
    return report(
        path,
        caption=f"../report/tables/{name}.rst",
        category=category,
        subcategory=subcategory,
        labels={"name": title, "format": "Parquet"},
    )


def sweep_figure_outputs(name):
    """The figures of one sweep (brute-force or continuation), captioned by figure kind."""
    spec = ALL_SWEEP_SPECS.get(name) or CONT_SPECS[name]
    group = "continuation" if spec.get("method") == "continuation" else "sweeps"
    return [
        report_figure(f"results/figures/{stem}.{ext}", group, figure.kind, title, "Sweeps", name)
        for figure, stem, title in sweep_figures(name, spec)
        for ext in FIGURE_FORMATS
    ]


# The job server (coatgear.stages.jobserver): script jobs of a local run without per-rule
# software environments fork from one warm interpreter instead of each starting cold.
_JOB_SERVERS = []


def start_job_server():
    """Start the job server for this run's script jobs (a local run with no --sdm only)."""
    from coatgear.stages import jobserver

    if workflow.remote_exec or workflow.subprocess_exec or not workflow.local_exec:
        return  # jobs on a cluster (or a job's own Snakemake there): each starts cold
    if getattr(getattr(workflow, "deployment_settings", None), "deployment_method", None):
        return  # conda, apptainer or env-modules: a job runs in its own software, not ours
    server = jobserver.start()
    if server is not None:
        _JOB_SERVERS.append(server)


def stop_job_server():
    while _JOB_SERVERS:
        _JOB_SERVERS.pop().stop()


# A script job of a run with a job server (a thread of this process: force-use-threads in the
# profile) runs its adapter here and hands the stage to the server, instead of starting an
# interpreter for the adapter (0.2-0.3 CPU-s a job, most of it importing Snakemake to unpickle
# its job object): coatgear.stages.jobserver.run_adapter. Anything else (no server, a software
# environment, a shadow directory, a benchmark) runs as Snakemake runs any script.
_SNAKEMAKE_SCRIPT = globals()["script"]
# the adapter's snakemake object: the first nine arguments of Snakemake's script(), by these names
_SCRIPT_JOB_FIELDS = ("input", "output", "params", "wildcards", "threads", "resources", "log", "config", "rule")


def _script_or_server(path, basedir, *args, **kwargs):
    # Snakemake's script(path, basedir, input, output, params, wildcards, threads, resources, log, config,
    # rulename, conda_env, conda_base_path, container_img, singularity_args, env_modules, bench_record, ...,
    # shadow_dir, ...): positional, so that no argument takes the name of a Snakefile keyword (snakefmt)
    conda_env, container_img, env_modules, bench_record = args[9], args[11], args[13], args[14]
    adapter = None
    if _JOB_SERVERS and not (conda_env or container_img or env_modules or bench_record is not None):
        rest = args[15:]
        shadow_dir = rest[3] if len(rest) > 3 else kwargs.get("shadow_dir")
        folder = basedir.get_path_or_uri(secret_free=True) if hasattr(basedir, "get_path_or_uri") else None
        candidate = os.path.join(str(folder), str(path)) if folder else None
        if not shadow_dir and candidate and candidate.endswith(".py") and os.path.isfile(candidate):
            adapter = candidate
    if adapter is not None:
        from types import SimpleNamespace

        from coatgear.stages.jobserver import run_adapter

        job = SimpleNamespace(**dict(zip(_SCRIPT_JOB_FIELDS, args[:9])))
        if run_adapter(adapter, job, args[4], args[5].get("tmpdir")):
            return
    return _SNAKEMAKE_SCRIPT(path, basedir, *args, **kwargs)


globals()["script"] = _script_or_server
