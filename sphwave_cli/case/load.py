"""Read a TOML case, apply command-line overrides, check it against the schema, build a ``Case``.

Every problem is reported as one line ``FILE: key.path: what is wrong (what is allowed)``; all
problems are collected and raised together as one ``CaseError``. The three steps are modules of
their own: ``case.parse`` (TOML and overrides), ``case.validate`` (the schema's generic checks)
and ``case.checks`` (checks across keys).
"""
from __future__ import annotations

from pathlib import Path

from sphwave_cli.case import schema
from sphwave_cli.case.checks import check_consistency
from sphwave_cli.case.parse import apply_override, read_case_file
from sphwave_cli.case.schema import Case
from sphwave_cli.case.validate import build, one_line
from sphwave_cli.errors import CaseError


def load_case(path, overrides=()) -> Case:
    """Load, override (``key.path=value`` strings) and validate a case file."""
    path = Path(path)
    raw = read_case_file(path)
    for item in overrides:
        apply_override(raw, item, path)
    return case_from_dict(raw, source=str(path))


def case_from_dict(raw: dict, source="<case>") -> Case:
    """Validate a parsed case document and build the ``Case`` (raises ``CaseError``)."""
    errors: list[str] = []
    raw = _with_model(raw)
    case = build(Case, raw, "", errors)
    if not errors:
        check_consistency(case, errors, source)
    if errors:
        raise CaseError([one_line(f"{source}: {e}") for e in errors])
    return case


def _with_model(raw: dict) -> dict:
    """The document with the keys of its named ``model`` set filled in where it does not give
    them (``schema.MODELS``); an unknown name is left for the schema check to report."""
    name = raw.get("model")
    bundle = schema.MODELS.get(name) if isinstance(name, str) else None
    if bundle is None:
        return raw
    out = dict(raw)
    for table, keys in bundle.items():
        given = out.get(table, {})
        if not isinstance(given, dict):
            continue  # the schema check names the bad table
        out[table] = {**keys, **given}
    return out
