"""Figures: :mod:`.style` (fixed style, deterministic writer), :mod:`.paper` (paper Figs. 5–13),
:mod:`.sweeps` (bifurcation, frequency response, periodicity, design maps) and
:mod:`.catalog` (the one list of figures, with their titles and draw functions)."""
