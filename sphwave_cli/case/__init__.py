"""Case files: the schema of every key, and loading/validation.

``load`` reads and validates a case in three steps, each a module: ``parse`` (TOML, overrides,
writing a resolved case), ``validate`` (the schema's generic checks), ``checks`` (across keys).
``derived`` computes every value derived from a case, once.
"""
from sphwave_cli.case.checks import case_warnings
from sphwave_cli.case.load import case_from_dict, load_case
from sphwave_cli.case.parse import apply_override, to_toml
from sphwave_cli.case.schema import Case

__all__ = ["Case", "load_case", "case_from_dict", "case_warnings", "to_toml", "apply_override"]
