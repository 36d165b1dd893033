# Helpers of stiffness.smk: the stiffness jobs' resources.


def is_fe_stiffness(skey):
    return PLAN.stiffness[skey]["stiffness"]["model"] == "fe"


def stiffness_mem_mb(wildcards):
    # the FE model's factorised stiffness matrices take a few GB at the default mesh
    return 8000 if is_fe_stiffness(wildcards.skey) else 1000


def stiffness_runtime_min(wildcards):
    return 30 if is_fe_stiffness(wildcards.skey) else 10


# The stiffness keys whose job also writes an FE stress table (stiffness.model = fe), and the others: two
# rules with one output pattern each, told apart by these exact-key patterns.
_FE_STRESS_KEYS = sorted(k for k, p in PLAN.stiffness.items() if p.get("stresses") is not None)
FE_STRESS_STIFFNESS = "|".join(_FE_STRESS_KEYS) or "(?!)"
# (every key is 20 hex digits, so a key that starts with an FE key is that key)
TABLE_ONLY_STIFFNESS = "(?!{})[0-9a-f]{{20}}".format(FE_STRESS_STIFFNESS) if _FE_STRESS_KEYS else "[0-9a-f]{20}"
