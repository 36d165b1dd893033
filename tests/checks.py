"""Checks and stand-ins shared by several test modules (imported as ``checks``; tests/ is on sys.path)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml


def mesh_period_column_error(ob, P, p, curve, y0) -> float:
    """The orbit flow's ∂y(τ=1)/∂T_m (the continuation's speed column) against central differences in
    T_m, as the largest scaled difference over the largest scaled column entry."""
    fl = ob.flow(p, curve, y0, 1, sens=ob.mesh_period_sensitivity(p))
    t_m = p[P.P_TMESH]
    h = 1e-5 * t_m
    plus = ob.flow(ob.with_mesh_frequency(p, 1 / (t_m + h)), curve, y0, 1, variational=False).y_end
    minus = ob.flow(ob.with_mesh_frequency(p, 1 / (t_m - h)), curve, y0, 1, variational=False).y_end
    sc = ob.state_scale(p)
    fd = (plus - minus) / (2 * h) / sc
    return float(np.max(np.abs(fl.sensitivity / sc - fd)) / np.max(np.abs(fd)))


def fake_snakemake_runs(tmp_path, monkeypatch, cli, config: dict) -> list:
    """Write ``config`` as tmp_path/config/config.yaml, work there, and replace the CLI's Snakemake call:
    the returned list collects the config overlay of each call (nothing runs)."""
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    monkeypatch.chdir(tmp_path)
    calls = []

    def fake_snakemake(cmd, filtered):
        calls.append(yaml.safe_load(Path(cmd[cmd.index("--configfile") + 2]).read_text()))
        return 0

    monkeypatch.setattr(cli, "execute", fake_snakemake)
    return calls


def monodromy_errors(ob, p, curve, y0, bare: bool = True) -> tuple[float, float]:
    """The variational monodromy Φ over one period against central differences of the flow (state-scaled),
    with and without the saltation matrices, each as the largest difference over the largest entry of
    the finite-difference Φ: (with saltation, without; NaN unless ``bare``)."""
    sc = ob.state_scale(p)

    def scaled(m):
        return m * sc[None, :] / sc[:, None]

    m_fd = scaled(ob.monodromy_fd(p, curve, y0, 1, rel_step=1e-4))
    norm = np.max(np.abs(m_fd))
    m_var = scaled(ob.flow(p, curve, y0, 1).monodromy)
    without = np.nan
    if bare:
        m_bare = scaled(ob.flow(p, curve, y0, 1, saltation=False).monodromy)
        without = float(np.max(np.abs(m_bare - m_fd)) / norm)
    return float(np.max(np.abs(m_var - m_fd)) / norm), without


#: The response columns two runs of one physics must share (the paper model against the per-pair model with
#: zero modifications and the sine STE on every pair, tests/test_dynamics_per_pair.py, test_friction_per_pair.py).
IDENTITY_COLUMNS = ("x_p_m", "y_p_m", "x_g_m", "y_g_m", "u_m", "x_p_dot_m_per_s", "y_p_dot_m_per_s", "u_dot_m_per_s",
                    "delta_m", "f_delta_m", "W_N", "W_pair0_N", "W_pair1_N", "F_fric_N", "M_fric_pinion_Nm")


def relative_difference(a, b) -> float:
    """max |a − b| over max |a| (1e-300 for an all-zero a)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-300))


def assert_same_run(a, b, columns=IDENTITY_COLUMNS, rel: float = 1e-9) -> None:
    """Two simulation results of one physics: the response ``columns``, the contact state, every exact per-period
    statistic and the Poincaré section agree to ``rel``."""
    for col in columns:
        assert relative_difference(a.response[col], b.response[col]) < rel, col
    assert np.array_equal(a.response["contact_state"], b.response["contact_state"])
    for frame in ("periods", "section"):
        for col in getattr(a, frame).columns:
            assert relative_difference(getattr(a, frame)[col], getattr(b, frame)[col]) < rel, (frame, col)
