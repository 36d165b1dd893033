"""Configuration: the one place that validates, resolves and converts the config.

- :mod:`.schema` — the schema (package data), duplicate-key-refusing YAML, number
  normalisation, validation with every error at once, defaults;
- :mod:`.plan` — resolved cases, the sweeps of each section, the whole plan (the one module
  that assembles it);
- :mod:`.keys` — content keys and the stage parameters they hash;
- :mod:`.sweeps`, :mod:`.continuation` — brute-force and continuation sweeps: defaults, checks,
  jobs and their keys; :mod:`.sweep_spec` — what both read (method, swept parameters);
- :mod:`.convert`, :mod:`.convert_dynamics` — config units to the library's SI dataclasses;
- :mod:`.codehash` — which code can change a stage's bytes;
- :mod:`.reference` — config/README.md from the schema.
"""

from .plan import CasePlan, WorkflowPlan, plan_cases, plan_workflow
from .schema import ConfigError, load_config, read_yaml, validate_config

__all__ = ["CasePlan", "ConfigError", "WorkflowPlan", "load_config", "plan_cases", "plan_workflow", "read_yaml",
           "validate_config"]
