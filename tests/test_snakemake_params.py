"""coatgear.stages.snakemake_params: Snakemake compares job params as before, without importing pandas."""

from __future__ import annotations

import json
import subprocess
import sys

CODE = """
import json, sys
import snakemake.persistence as persistence
from coatgear.stages.job import Annotation
{patch}
cls = next(c for c in vars(persistence).values()
           if isinstance(c, type) and isinstance(c.__dict__.get("_serialize_param"), property))
Bare = type("Bare", (cls,), {{}})
Bare.__abstractmethods__ = frozenset()  # an instance without its records: only its serialiser is used
self = object.__new__(Bare)
values = ['{{"b":1,"a":[1.5,2]}}', 3, 2.5, None, True, ("x", 1), ["y"], {{"k": "v"}}, Annotation("soft; stiff")]
out = [self._serialize_param(v) for v in values]
print(json.dumps({{"out": [o if isinstance(o, str) else repr(type(o)) for o in out],
                  "pandas": "pandas" in sys.modules}}))
"""


def _run(patch: str) -> dict:
    proc = subprocess.run([sys.executable, "-c", CODE.format(patch=patch)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return json.loads(proc.stdout)


def test_params_serialise_as_snakemakes_own_without_pandas():
    ours = _run("from coatgear.stages.snakemake_params import compare_params_without_pandas\n"
                "assert compare_params_without_pandas()")
    theirs = _run("")
    assert theirs["pandas"] and not ours["pandas"]  # Snakemake alone imports pandas to compare params
    assert ours["out"] == theirs["out"]


def test_with_pandas_imported_snakemakes_serialiser_applies():
    ours = _run("import pandas\nfrom coatgear.stages.snakemake_params import compare_params_without_pandas\n"
                "compare_params_without_pandas()")
    assert ours["pandas"] and ours["out"] == _run("")["out"]


STORE = """
import json, sys
import numpy as np
from snakemake.iocontainers import Params, Snakemake
from coatgear.stages.job import Annotation
{patch}
params = Params(fromdict={{"spec": '{{"a":1}}', "cases": Annotation("soft"), "grid": np.arange(3.0), "n": 2,
                          "nested": {{"x": [1, 2]}}}})
sm = object.__new__(Snakemake)
sm._safely_store_params(params)
print(json.dumps({{"values": [str(v) for v in sm._params_store], "names": repr(list(sm._params_store._get_names())),
                  "types": {{str(k): v for k, v in sm._params_types.items()}}, "pandas": "pandas" in sys.modules}}))
"""


def test_a_script_jobs_params_are_stored_as_by_snakemake_without_pandas():
    def run(patch):
        proc = subprocess.run([sys.executable, "-c", STORE.format(patch=patch)], capture_output=True, text=True,
                              timeout=120)
        assert proc.returncode == 0, proc.stderr[-2000:]
        return json.loads(proc.stdout)

    ours = run("from coatgear.stages.snakemake_params import compare_params_without_pandas\n"
               "assert 'Snakemake._safely_store_params' in compare_params_without_pandas()")
    theirs = run("")
    assert theirs["pandas"] and not ours["pandas"]
    assert ours["types"] == {"2": "np.ndarray"}
    assert {k: v for k, v in ours.items() if k != "pandas"} == {k: v for k, v in theirs.items() if k != "pandas"}
