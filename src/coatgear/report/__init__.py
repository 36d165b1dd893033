"""The reproduction report: :mod:`.summary` (one row per case), :mod:`.claims` (the paper's
claims with verdicts computed from the numbers) and :mod:`.html` (the self-contained page)."""
