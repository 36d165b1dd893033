"""Check a finished run: every figure and the report exist, every claim has a verdict and explanation.

    python -m coatgear.check_outputs results

Exits non-zero with one line per problem. CI runs it after ``snakemake -j2 all``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .figures.catalog import CASE_FIGURES, FIGURE_FORMATS
from .io import read_table
from .report.claims import VERDICTS


def problems(results: Path) -> list[str]:
    out = []
    for stem in (f.stem for f in CASE_FIGURES):
        for ext in FIGURE_FORMATS:
            f = results / "figures" / f"{stem}.{ext}"
            if not f.is_file() or f.stat().st_size == 0:
                out.append(f"missing figure {f}")
    html = results / "report.html"
    if not html.is_file() or "<html" not in html.read_text(encoding="utf-8"):
        out.append(f"missing or empty report {html}")
    claims_path = results / "claims.parquet"
    if not claims_path.is_file():
        return out + [f"missing claims table {claims_path}"]
    claims, _ = read_table(claims_path)
    for _, row in claims.iterrows():
        if row["verdict"] not in VERDICTS:
            out.append(f"claim {row['claim']!r}: verdict {row['verdict']!r} is not one of {VERDICTS}")
        if not str(row["explanation"]).strip():
            out.append(f"claim {row['claim']!r}: verdict {row['verdict']!r} has no explanation")
    for sweep_dir in sorted((results / "sweeps").glob("*")) if (results / "sweeps").is_dir() else []:
        for what in ("points", "poincare"):
            if not (sweep_dir / f"{what}.parquet").is_file():
                out.append(f"sweep {sweep_dir.name!r}: missing {what}.parquet")
        if not list((results / "figures").glob(f"sweep_{sweep_dir.name}_*.png")):
            out.append(f"sweep {sweep_dir.name!r}: no figure")
    if (results / "summary.parquet").is_file():
        summary, _ = read_table(results / "summary.parquet")
        for case in summary["case"]:
            for what in ("stiffness", "response", "steady", "poincare", "spectrum", "metrics"):
                if not (results / "cases" / case / f"{what}.parquet").is_file():
                    out.append(f"case {case!r}: missing {what}.parquet")
    else:
        out.append("missing results/summary.parquet")
    return out


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    results = Path(args[0] if args else "results")
    found = problems(results)
    for p in found:
        print(f"check_outputs: {p}", file=sys.stderr)
    if not found:
        n = len(list((results / "figures").glob("*.png")))
        print(f"check_outputs: {n} PNG figures (each with SVG), report.html and every claim verdict explained "
              f"in {results}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
