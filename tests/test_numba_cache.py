"""The numba cache of the API and the command line follows the dynamics source (coatgear.dynamics).

numba checks a cached function against its own file only, so without a cache per source state an edit of
friction.py would leave kernel.py's cached kernels, which inline it, running the old code."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import coatgear

PROBE = ("import os, coatgear.dynamics; from coatgear.dynamics import kernel; "
         "print(os.environ.get('NUMBA_CACHE_DIR', '')); print(kernel.rhs_call._cache._cache_path)")


def _probe(env_extra, pythonpath=None, drop=("NUMBA_CACHE_DIR",)):
    env = {k: v for k, v in os.environ.items() if k not in drop}
    env.update(env_extra)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=True)
    cache_dir, kernel_path = out.stdout.split("\n")[:2]
    return cache_dir, kernel_path


def test_the_default_cache_is_keyed_by_the_dynamics_source(tmp_path):
    base = tmp_path / "xdg"
    cache_dir, kernel_path = _probe({"XDG_CACHE_HOME": str(base)})
    assert Path(cache_dir).parent == base / "coatgear" / "numba" and len(Path(cache_dir).name) == 16
    assert Path(kernel_path).is_relative_to(cache_dir)  # numba caches the kernels there
    # a copy of the package with friction.py edited (a comment: numba's own check of kernel.py would pass)
    copy = tmp_path / "copy"
    shutil.copytree(Path(coatgear.__file__).parent, copy / "coatgear",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    with open(copy / "coatgear" / "dynamics" / "friction.py", "a") as f:
        f.write("\n# edited\n")
    edited_dir, _ = _probe({"XDG_CACHE_HOME": str(base)}, pythonpath=copy)
    assert Path(edited_dir).parent == Path(cache_dir).parent and edited_dir != cache_dir


def test_a_chosen_cache_is_kept_and_an_impossible_default_leaves_numba_its_own(tmp_path):
    chosen = tmp_path / "chosen"
    cache_dir, kernel_path = _probe({"NUMBA_CACHE_DIR": str(chosen)}, drop=())
    assert cache_dir == str(chosen) and Path(kernel_path).is_relative_to(chosen)
    not_a_folder = tmp_path / "file"
    not_a_folder.write_text("")
    cache_dir, kernel_path = _probe({"XDG_CACHE_HOME": str(not_a_folder)})
    assert cache_dir == "" and not Path(kernel_path).is_relative_to(tmp_path)
