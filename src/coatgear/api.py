"""The Python API: one case of a config, or a derived case, computed in-process, for notebooks.

- :func:`run_case` — stiffness, 6-DOF simulation and analysis of one case, through the
  very stage functions the workflow runs (:mod:`coatgear.stages`), so its numbers are the
  pipeline's bit for bit; returns a :class:`CaseResult` with every table and ``plot_*``
  methods drawn by :mod:`coatgear.figures`;
- :func:`stiffness_table` — a case's normalised mesh-stiffness table (the stiffness stage's
  model function);
- :func:`simulate` — a case's response (``coatgear.dynamics.simulate.run``, the dynamics
  stage's call), optionally over a table of your own;
- :func:`derive_case` — a case with the operating point or coating changed, named
  ``<case>@<value><unit>,…`` (``soft@3000rpm``); the command line uses the same names.

Without a config (``None``) a case is the schema's defaults: the paper's FZG-A pair,
20CrMnTi substrate, 55 µm coating, 60 N m at 1500 rpm (Xiao et al. 2020, Tables 1–3), and the
paper's three cases ``soft``, ``uncoated`` (the reference) and ``stiff`` are there, as in
config/config.yaml.
Everything here imports numba, pandas or matplotlib only when it runs.
"""

from __future__ import annotations

import copy
import hashlib
import re
import tempfile
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

# keyword of run_case / --flag of `coatgear run`  ->  unit that tags its value in a derived case's name
# (soft@3000rpm,100Nm). No '=' in names: pyarrow and pandas read a directory named a=b as a partition column.
OVERRIDE_TAGS = {"rpm": "rpm", "mesh_frequency_Hz": "Hz", "torque_Nm": "Nm", "coating_E_GPa": "GPa",
                 "thickness_um": "um", "friction_coefficient": "mu", "friction_model": "",
                 "viscosity_mPa_s": "mPas", "roughness_um": "umrough"}
#: ``friction_model``'s tag is the model's name alone (``soft@xu2007``), not a number with a unit
FRICTION_MODELS = ("constant", "benedict_kelley", "xu2007")
_KEYWORD_OF_TAG = {tag: kw for kw, tag in OVERRIDE_TAGS.items() if kw != "friction_model"}
_TAGGED = re.compile(r"^(-?[0-9]+(?:\.[0-9]*)?(?:e-?[0-9]+)?)([A-Za-z]+)$")
_LABEL_UNITS = {"rpm": "{:g} rpm", "mesh_frequency_Hz": "f_m = {:g} Hz", "torque_Nm": "T_p = {:g} N m",
                "coating_E_GPa": "E_c = {:g} GPa", "thickness_um": "h = {:g} µm", "friction_coefficient": "μ = {:g}",
                "friction_model": "friction {}", "viscosity_mPa_s": "η₀ = {:g} mPa s", "roughness_um": "S = {:g} µm"}
MAX_CASE_NAME = 64  # the schema's limit (case names become directory names)
#: the config of ``None``: the schema's defaults (the paper's pair, Tables 1–3) with the paper's three
#: coating cases of config/config.yaml (E_c = 105, 210 = E_s and 420 GPa) under the same names and
#: its sampling, so that each has the content keys of the shipped config's case (tested)
DEFAULT_CONFIG: dict = {"solver": {"samples_per_mesh_period": 256},
                        "cases": {"soft": {"label": "E_c = 105 GPa", "coating": {"E_GPa": 105.0}},
                                  "uncoated": {"label": "E_c = E_s = 210 GPa", "coating": {"E_GPa": 210.0}},
                                  "stiff": {"label": "E_c = 420 GPa", "coating": {"E_GPa": 420.0}}},
                        "reference_case": "uncoated"}


def _config_error(message: str):
    from .config import ConfigError

    return ConfigError(message)


def load_raw_config(config_or_path) -> tuple[dict, str]:
    """(the config as written, where it came from): a path (YAML, duplicate keys refused), a
    mapping (copied) or None (:data:`DEFAULT_CONFIG`)."""
    if config_or_path is None:
        return copy.deepcopy(DEFAULT_CONFIG), "<defaults>"
    if isinstance(config_or_path, Mapping):
        return copy.deepcopy(dict(config_or_path)), "<dict>"
    from .config import read_yaml

    return read_yaml(config_or_path), str(config_or_path)


def _format_value(value: float) -> str:
    """A number for a case name: integers without '.0', no '+' (the name pattern has none)."""
    v = float(value)
    if v.is_integer() and abs(v) < 1e15:
        return str(int(v))
    return repr(v).replace("e+", "e")


def parse_case_name(name: str) -> tuple[str, dict[str, float]]:
    """``soft@3000rpm,420GPa`` -> ``("soft", {"rpm": 3000.0, "coating_E_GPa": 420.0})``."""
    base, _, tail = name.partition("@")
    overrides = {}
    for item in filter(None, tail.split(",")):
        if item in FRICTION_MODELS:
            overrides["friction_model"] = item
            continue
        m = _TAGGED.match(item)
        if not m or m.group(2) not in _KEYWORD_OF_TAG:
            raise _config_error(f"case {name!r}: {item!r} is not <value><unit> with a unit of "
                                f"{', '.join(filter(None, OVERRIDE_TAGS.values()))}, or a friction model "
                                f"({', '.join(FRICTION_MODELS)}) (e.g. {base}@3000rpm,100Nm)")
        overrides[_KEYWORD_OF_TAG[m.group(2)]] = float(m.group(1))
    return base, overrides


def derive_case(cfg: Mapping, case: str, **overrides) -> tuple[str, dict]:
    """The name and the ``cases`` entry of *case* with *overrides* applied.

    *case* is a case of ``cfg["cases"]`` or a derived name (``soft@3000rpm``), whose tags
    are applied first. Keywords (each None = unchanged): ``rpm`` or ``mesh_frequency_Hz``
    (replace the case's speed, in whatever unit it was given), ``torque_Nm`` (the pinion
    torque; the brake torque follows the torque balance T_p z_g/z_p), ``coating_E_GPa``,
    ``thickness_um``, ``friction_coefficient`` (the constant Coulomb μ, ``dynamics.friction_coefficient``,
    tag ``mu``: ``soft@0.03mu``), ``friction_model`` (``dynamics.friction.model``, tagged by its name:
    ``soft@xu2007``), ``viscosity_mPa_s`` and ``roughness_um`` (``dynamics.friction.lubricant.viscosity_mPa_s``
    and ``dynamics.friction.roughness_um``, tags ``mPas`` and ``umrough``; a lubricated model takes the ones
    not given from the case's and the config's ``dynamics.friction``); and any config section (``solver={"span_mesh_periods": 100}``),
    deep-merged into the case. Without overrides the case is returned unchanged, under its
    own name, so a derived case with the same physics as a configured one shares its
    content keys and results.
    """
    from .config.convert_operating import SPEED_KEYS
    from .config.schema import BASE_SECTIONS, deep_merge

    base, tagged = parse_case_name(case)
    cases = cfg.get("cases") or {}
    if base not in cases:
        raise _config_error(f"cases: no case named {base!r} (cases: {', '.join(sorted(cases)) or 'none'})")
    unknown = sorted(set(overrides) - set(OVERRIDE_TAGS) - set(BASE_SECTIONS))
    if unknown:
        raise _config_error(f"unknown override {', '.join(unknown)} (known: "
                            f"{', '.join(list(OVERRIDE_TAGS) + list(BASE_SECTIONS))})")
    values = {**tagged, **{k: v for k, v in overrides.items() if k in OVERRIDE_TAGS and v is not None}}
    sections = {k: v for k, v in overrides.items() if k in BASE_SECTIONS and v is not None}
    if "rpm" in values and "mesh_frequency_Hz" in values:
        raise _config_error(f"case {case!r}: give the speed once, as rpm or as a mesh frequency, not both")
    entry = copy.deepcopy(cases[base])
    if not values and not sections:
        return base, entry
    if values:
        op = {k: v for k, v in entry.get("operating", {}).items()
              if not (k in SPEED_KEYS and ({"rpm", "mesh_frequency_Hz"} & set(values)))}
        if "rpm" in values:
            op["speed_pinion_rpm"] = values["rpm"]
        if "mesh_frequency_Hz" in values:
            op["mesh_frequency_Hz"] = values["mesh_frequency_Hz"]
        if "torque_Nm" in values:
            op["torque_pinion_Nm"] = values["torque_Nm"]
            op.pop("torque_gear_Nm", None)  # the balanced brake torque of the new drive torque
        if op:
            entry["operating"] = op
        coating = dict(entry.get("coating", {}))
        if "coating_E_GPa" in values:
            coating["E_GPa"] = values["coating_E_GPa"]
        if "thickness_um" in values:
            coating["thickness_um"] = values["thickness_um"]
        if coating:
            entry["coating"] = coating
        if "friction_coefficient" in values:
            entry["dynamics"] = {**(entry.get("dynamics") or {}),
                                 "friction_coefficient": values["friction_coefficient"]}
        if {"friction_model", "viscosity_mPa_s", "roughness_um"} & set(values):
            # into the case's own friction block: the planner deep-merges it over the config's
            friction = copy.deepcopy((entry.get("dynamics") or {}).get("friction") or {})
            if "friction_model" in values:
                friction["model"] = values["friction_model"]
            if "viscosity_mPa_s" in values:
                friction["lubricant"] = {**(friction.get("lubricant") or {}), "viscosity_mPa_s": values["viscosity_mPa_s"]}
            if "roughness_um" in values:
                friction["roughness_um"] = values["roughness_um"]
            entry["dynamics"] = {**(entry.get("dynamics") or {}), "friction": friction}
    for section, value in sections.items():
        entry[section] = deep_merge(entry.get(section) or {}, value) if isinstance(value, Mapping) else value
    order = [k for k in OVERRIDE_TAGS if k in values]
    tags = [values[k] if k == "friction_model" else f"{_format_value(values[k])}{OVERRIDE_TAGS[k]}" for k in order]
    name = f"{base}@{','.join(tags)}" if tags else base
    if sections:  # section overrides have no tag: a short hash of them keeps twins apart
        from .io import canonical_json

        name += ("," if tags else "@") + "cfg" + hashlib.sha256(canonical_json(sections).encode()).hexdigest()[:8]
    if len(name) > MAX_CASE_NAME:
        raise _config_error(f"case {name!r}: a derived case name is at most {MAX_CASE_NAME} characters "
                            f"(it is {len(name)}); use a shorter base case name")
    coating_given = {"coating_E_GPa", "thickness_um"} & set(values)
    coating_label = _coating_label(cfg, entry) if coating_given else None
    label = coating_label or entry.get("label", base)
    entry["label"] = ", ".join([label] + [_LABEL_UNITS[k].format(values[k]) for k in order
                                          if not (coating_label and k in coating_given)])
    return name, entry


def _coating_label(cfg: Mapping, entry: Mapping) -> str | None:
    """A derived case's coating in words, from its resolved values (never the parent's label, which
    described the parent's coating): ``E_c = 650 GPa, h = 55 µm``, or ``uncoated (…)`` when the layer
    is the substrate or has no thickness. None if the config does not validate (planning says why)."""
    from .config.schema import ConfigError, deep_merge, validate_config

    try:
        base = {k: v for k, v in cfg.items() if k not in ("cases", "reference_case", "sweeps", "sweeps_full")}
        valid = validate_config(base | {"cases": {"x": {}}, "reference_case": "x"})
    except ConfigError:
        return None
    coating = deep_merge(valid["coating"], entry.get("coating") or {})
    E_s = deep_merge(valid["substrate"], entry.get("substrate") or {})["E_GPa"]
    E_c, h = float(coating["E_GPa"]), float(coating["thickness_um"])
    if h == 0.0:
        return "uncoated (h = 0 µm)"
    if E_c == E_s:
        return f"uncoated (E_c = E_s = {E_s:g} GPa)"
    return f"E_c = {E_c:g} GPa, h = {h:g} µm"


def plan_single(cfg: Mapping, case: str, base_dir: Path | None = None, **overrides):
    """The :class:`coatgear.config.CasePlan` of one (possibly derived) case, checked as the
    workflow checks it (schema, geometry, operating limits, tables); ConfigError lists every problem."""
    from .config import plan_cases, validate_config

    name, entry = derive_case(cfg, case, **overrides)
    one = {k: copy.deepcopy(v) for k, v in cfg.items() if k not in ("cases", "sweeps", "sweeps_full")}
    one.update(cases={name: entry}, reference_case=name)
    return plan_cases(validate_config(one), Path.cwd() if base_dir is None else base_dir)[name]


# --------------------------------------------------------------------------- engineering units
def engineering_summary(metrics: Mapping, stiffness, resolved: Mapping) -> list[tuple[str, float, float, str]]:
    """(quantity, value, uncertainty, unit) rows of one case in the units engineers read:
    µm, N, N/µm, kHz, rpm, %. ``metrics`` is the one-row metrics table (or its row),
    ``stiffness`` the stiffness table, ``resolved`` the case's resolved config. The uncertainty
    is NaN where there is no estimate and 0 for the inputs (given, exact)."""
    from .config.convert_operating import rpm_of_rad_per_s

    row = metrics.iloc[0].to_dict() if hasattr(metrics, "iloc") else dict(metrics)
    nan = float("nan")

    def m(key, scale=1.0):
        return float(row.get(key, nan)) * scale, float(row.get(f"{key}_unc", nan)) * scale

    op, coat = resolved["operating"], resolved["coating"]
    k = stiffness["k_mesh_N_per_m"].to_numpy(dtype=float) * 1e-6
    rows = [
        # inputs (and the mesh frequency, fixed by the speed): uncertainty 0, printed as given
        ("pinion speed", rpm_of_rad_per_s(op["speed_pinion_rad_per_s"]), 0.0, "rpm"),
        ("mesh frequency", m("mesh_frequency_Hz", 1e-3)[0], 0.0, "kHz"),
        ("pinion torque", op["torque_pinion_Nm"], 0.0, "N m"),
        ("coating modulus E_c", coat["E_GPa"], 0.0, "GPa"),
        ("coating thickness", coat["thickness_um"], 0.0, "µm"),
        ("mesh stiffness mean", float(k.mean()), nan, "N/µm"),
        ("mesh stiffness min", float(k.min()), nan, "N/µm"),
        ("mesh stiffness max", float(k.max()), nan, "N/µm"),
        ("DTE delta mean", *m("delta_m_mean", 1e6), "µm"),
        ("DTE delta peak-to-peak", *m("delta_m_p2p", 1e6), "µm"),
        ("DTE delta RMS", *m("delta_m_rms", 1e6), "µm"),
        ("pinion x_p peak-to-peak (OLOA)", *m("x_p_m_p2p", 1e6), "µm"),
        ("pinion y_p peak-to-peak (LOA)", *m("y_p_m_p2p", 1e6), "µm"),
        ("nominal mesh force", *m("nominal_force_N"), "N"),
        ("mesh force mean", *m("W_N_mean"), "N"),
        ("mesh force max", *m("W_N_max"), "N"),
        ("dynamic factor W_max/W_0", *m("dynamic_factor"), ""),
        ("teeth apart", *m("frac_teeth_apart", 100.0), "%"),
        ("back-side contact", *m("frac_back_contact", 100.0), "%"),
        ("double-pair contact", *m("frac_double_contact", 100.0), "%"),
        ("friction power loss", *m("friction_power_W"), "W"),
        ("friction loss of T_p omega_p", *m("friction_loss_percent"), "%"),
        ("damped mesh mode", *m("f_damped_1_Hz", 1e-3), "kHz"),
        ("its damping ratio", *m("zeta_damped_1", 100.0), "%"),
    ]
    return rows


def format_summary(rows, title: str = "", periodicity: str | None = None) -> str:
    """The rows of :func:`engineering_summary` as an aligned text table (digits: :mod:`coatgear.numbers`)."""
    import math

    from .numbers import format_given, format_uncertain, is_roundoff, unit_text

    width = max(len(r[0]) for r in rows)
    lines = [title] if title else []
    for quantity, value, unc, unit in rows:
        if math.isnan(value):
            continue
        if unc == 0.0 or is_roundoff(value, unc):  # an input, or a value exact to ten digits
            text = format_given(value)
        else:
            text = format_uncertain(value, None if math.isnan(unc) else unc)
        lines.append(f"  {quantity:<{width}}  {text:>26}  {unit_text(unit)}".rstrip())
    if periodicity:
        lines.append(f"  {'periodicity of delta':<{width}}  {periodicity:>26}")
    return "\n".join(lines)


def comparison_table(rows_by_case: Mapping[str, list], reference: str):
    """Cases side by side: one row per quantity of :func:`engineering_summary`, per case its value,
    uncertainty and change against ``reference`` in % (with the change's uncertainty, u_case + u_ref
    over ``|ref|``). Returns a DataFrame with columns ``quantity``, ``unit``, then ``<case>``,
    ``<case>_unc``, ``<case>_change_pct``, ``<case>_change_pct_unc`` for each case in the given order."""
    import math

    import pandas as pd

    if reference not in rows_by_case:
        raise ValueError(f"reference case {reference!r} is not among the cases {list(rows_by_case)}")
    values = {case: {q: (v, u) for q, v, u, _ in rows} for case, rows in rows_by_case.items()}
    ref = values[reference]
    out = []
    for quantity, _, _, unit in rows_by_case[reference]:
        row = {"quantity": quantity, "unit": unit if unit != "1" else ""}
        for case in rows_by_case:
            v, u = values[case].get(quantity, (math.nan, math.nan))
            rv, ru = ref[quantity]
            change = 100.0 * (v - rv) / abs(rv) if rv and math.isfinite(rv) else math.nan
            u_change = (100.0 * ((0 if math.isnan(u) else u) + (0 if math.isnan(ru) else ru)) / abs(rv)
                        if rv and math.isfinite(rv) and not (math.isnan(u) and math.isnan(ru)) else math.nan)
            row.update({case: v, f"{case}_unc": u, f"{case}_change_pct": change, f"{case}_change_pct_unc": u_change})
        out.append(row)
    return pd.DataFrame(out)


def format_comparison(table, reference: str, titles: Mapping[str, str] | None = None) -> str:
    """:func:`comparison_table` as aligned text: per case the value (one digits rule per row) and,
    beside every case but the reference, its change in %."""
    import math

    from .numbers import format_change, format_given, format_row, is_roundoff

    cases = [c for c in table.columns if c not in ("quantity", "unit") and not c.endswith(("_unc", "_pct"))]
    cells = []
    for _, r in table.iterrows():
        exact = [r[f"{c}_unc"] == 0.0 or is_roundoff(r[c], r[f"{c}_unc"]) for c in cases]
        # inputs, and values exact to ten digits, as given; the rest under the one digits rule
        vals = [format_given(r[c]) if e else t for c, e, t in
                zip(cases, exact, format_row([r[c] for c in cases], [r[f"{c}_unc"] for c in cases]))]
        row = []
        for c, text in zip(cases, vals):
            change, u = r[f"{c}_change_pct"], r[f"{c}_change_pct_unc"]
            if c != reference and math.isfinite(change) and text != "—":
                text += f" ({format_change(change, None if is_roundoff(change, u) else u)})"
            row.append(text)
        cells.append((r["quantity"], row, r["unit"]))
    heads = [c + (" (reference)" if c == reference else "") for c in cases]
    widths = [max(len(h), *(len(row[i]) for _, row, _ in cells)) for i, h in enumerate(heads)]
    qw = max(len(q) for q, _, _ in cells)
    lines = []
    if titles:
        lines += [f"{c}: {titles[c]}" for c in cases if c in titles]
    lines.append(f"  {'':<{qw}}  " + "  ".join(f"{h:>{w}}" for h, w in zip(heads, widths)))
    for q, row, unit in cells:
        if all(t == "—" for t in row):
            continue
        lines.append((f"  {q:<{qw}}  " + "  ".join(f"{t:>{w}}" for t, w in zip(row, widths)) + f"  {unit}").rstrip())
    return "\n".join(lines)


# --------------------------------------------------------------------------- figures without files
_FIGURE_LOCK = threading.Lock()


def _figure_of(draw, *args, **kwargs):
    """The matplotlib Figure a :mod:`coatgear.figures` draw function builds, without writing it.

    The draw functions render and save in one call (:func:`coatgear.figures.style.render`);
    here their ``save`` is replaced for the duration of the call by one that keeps the figure.
    """
    from .figures import style

    kept = []
    with _FIGURE_LOCK:
        real = style.save
        style.save = lambda fig, stem: kept.append(fig) or []
        try:
            draw(*args, stem="unused", **kwargs)
        finally:
            style.save = real
    return kept[0]


# axis labels of the response columns, as the case figures label them (figures/catalog.py)
_TIME_LABELS = {"delta_m": r"DTE $\delta$", "f_delta_m": r"mesh deflection $f(\delta)$", "W_N": "mesh force $W$",
                "x_p_m": "$x_p$", "y_p_m": "$y_p$", "x_g_m": "$x_g$", "y_g_m": "$y_g$", "e_m": "STE $e$"}


@dataclass(frozen=True)
class CaseResult:
    """One computed case: its plan (resolved config, content keys) and every table the pipeline writes.

    Tables and units as in docs/outputs.md: ``stiffness`` (per mesh phase), ``response``
    (sampled 6-DOF response), ``periods`` (exact per-period statistics), ``section`` (state
    at every t = n T_m), ``steady``, ``poincare``, ``spectrum`` and ``metrics`` (one row, each
    metric with its numerical uncertainty ``*_unc``). ``plan.key("analysis")`` is the key
    the workflow stores the same result under.
    """

    name: str
    label: str
    plan: Any
    stiffness: Any
    response: Any
    periods: Any
    section: Any
    steady: Any
    poincare: Any
    spectrum: Any
    metrics: Any
    meta: dict = field(default_factory=dict, repr=False)  # the response table's metadata

    def __repr__(self) -> str:
        return f"CaseResult({self.name!r}, label={self.label!r}, analysis key {self.plan.analysis_key})"

    def summary_rows(self) -> list[tuple[str, float, float, str]]:
        return engineering_summary(self.metrics, self.stiffness, self.plan.resolved)

    def summary(self) -> str:
        """The case in engineering units (µm, N, N/µm, kHz, %), as ``coatgear show`` prints it."""
        return format_summary(self.summary_rows(), f"{self.name}: {self.label}",
                              str(self.metrics["delta_periodicity"].iloc[0]))

    def plot_stiffness(self):
        """Mesh stiffness over two mesh periods (the paper's Fig. 6 for this case)."""
        from .figures.paper import fig6_stiffness_by_coating

        return _figure_of(fig6_stiffness_by_coating, {self.label: self.stiffness}, None)

    def plot_response(self, signal: str = "delta"):
        """Time history, phase portrait, Poincaré map and spectrum of ``signal`` (``delta``,
        ``x_p``, ``y_p``, ``x_g``, ``y_g``): the paper's Figs. 7, 9, 11 for this case."""
        from .figures.paper import four_panel

        return _figure_of(four_panel, self.steady, self.poincare, self.spectrum, signal, self.label)

    def plot_time(self, column: str = "delta_m", ylabel: str | None = None, n_periods: int = 6):
        """One response column (``delta_m``, ``W_N``, ``x_p_m`` …) over the last mesh periods."""
        from .figures.paper import overlay_time

        label = ylabel or _TIME_LABELS.get(column, column.replace("_", " "))
        return _figure_of(overlay_time, {self.label: self.steady}, column, label, n_periods=n_periods)


def _case_plan(config_or_path, case, overrides):
    cfg, _ = load_raw_config(config_or_path)
    if case is None:
        cases = list(cfg.get("cases") or {})
        case = cfg.get("reference_case", "uncoated") if len(cases) != 1 else cases[0]
    return plan_single(cfg, case, **overrides)


def run_case(config_or_path=None, case: str | None = None, **overrides) -> CaseResult:
    """Compute one case in-process, without Snakemake, as the workflow would; see :func:`derive_case`
    for *overrides* (``rpm=3000``, ``torque_Nm=100``, ``coating_E_GPa=420``, ``solver={...}`` …).

    *config_or_path*: a config file, a mapping, or None (the paper's defaults); *case*: a
    case name, a derived name (``soft@3000rpm``) or None (the reference case). Runs the
    stiffness, dynamics and analysis stages (:mod:`coatgear.stages`) on the case's plan into
    a temporary folder and reads the tables back, so every number, uncertainty included
    (the orbit re-shot at rtol/10 and rtol/100, or a second run at rtol/10 where no orbit
    converges: :mod:`coatgear.analysis.orbit`, :mod:`coatgear.analysis.uncertainty`), is the pipeline's.
    Stiffness-table paths are relative to the working directory, as in the workflow.
    """
    from . import io
    from .stages.analysis import run_analysis
    from .stages.dynamics import DYNAMICS_PRODUCTS, run_dynamics
    from .stages.stiffness import run_stiffness

    plan = _case_plan(config_or_path, case, overrides)
    with tempfile.TemporaryDirectory(prefix="coatgear-") as tmp:
        d = Path(tmp)
        s_path = run_stiffness(io.canonical_json(plan.stiffness_params), plan.stiffness_key, d / "stiffness.parquet",
                               Path.cwd())
        dyn = {w: d / f"{w}.parquet" for w in DYNAMICS_PRODUCTS}
        run_dynamics(io.canonical_json(plan.dynamics_params), plan.dynamics_key, s_path, dyn, cases=plan.name)
        products = ("steady", "poincare", "spectrum", "metrics")
        ana = {w: d / "analysis" / f"{w}.parquet" for w in products}
        run_analysis(io.canonical_json(plan.analysis_params), plan.analysis_key, {**dyn, "stiffness": s_path}, ana)
        tables = {w: io.read_table(p)[0] for w, p in {**dyn, **ana}.items()}
        meta = io.read_table(dyn["response"])[1]
        stiffness = io.read_table(s_path)[0]
    return CaseResult(plan.name, plan.label, plan, stiffness, meta=meta, **tables)


def stiffness_table(config_or_path=None, case: str | None = None, **overrides):
    """The normalised mesh-stiffness table of one case (columns in docs/outputs.md), from the
    model the case selects (built-in, FE, or an ingested file), as the stiffness stage builds it."""
    from .config.stiffness_models import stiffness_table as model_table

    plan = _case_plan(config_or_path, case, overrides)
    return model_table(plan.stiffness_params, Path.cwd())[0]


def ltca(config_or_path=None, case: str | None = None, **overrides):
    """The loaded tooth contact analysis of one case at its torque, with its ``gear_pair.modifications``
    (:class:`coatgear.stiffness.ltca.LTCAResult`: ``frame()``, ``summary()``; docs/modifications.md), as the
    ``ltca`` target computes it. Always on the built-in compliances."""
    from .stages.ltca import _inputs, ltca_case_spec
    from .stiffness.ltca import builtin_ltca

    plan = _case_plan(config_or_path, case, overrides)
    spec = ltca_case_spec(plan.name, plan.stiffness_params)
    geom, substrate, coating, mods, settings = _inputs(spec)
    return builtin_ltca(geom, substrate, coating, spec["torque_pinion_Nm"], mods, settings)


def simulate(config_or_path=None, case: str | None = None, table=None, **overrides):
    """The 6-DOF response of one case (:class:`coatgear.dynamics.simulate.RunResult`: ``response``,
    ``periods``, ``section``, ``meta``), integrated as the dynamics stage does (paper Eqs. 1–9),
    over *table* if given (any normalised stiffness table), else over the case's own."""
    from .config.convert import gear_pair_spec
    from .config.convert_dynamics import dynamics_params, solver_settings
    from .dynamics.simulate import run
    from .geometry import mesh_geometry

    plan = _case_plan(config_or_path, case, overrides)
    if table is None:
        from .config.stiffness_models import stiffness_table as model_table

        table = model_table(plan.stiffness_params, Path.cwd())[0]
    p = plan.dynamics_params
    return run(table, mesh_geometry(gear_pair_spec(p["gear_pair"])),
               dynamics_params(p["operating"], p["dynamics"], p["gear_pair"]), solver_settings(p["solver"]),
               case=plan.name, stats_from_period=0)

