"""Case files as documents: read a TOML case, apply ``--set key.path=value`` overrides, write a
resolved case back as TOML. Nothing here knows what the keys mean (``case.validate`` and
``case.checks`` do).
"""
from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import tomli_w

from sphwave_cli.case.schema import Case
from sphwave_cli.case.validate import one_line
from sphwave_cli.errors import CaseError


def read_case_file(path) -> dict:
    """The parsed TOML document of a case file (raises ``CaseError`` naming the file)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseError(f"{path}: no such case file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(f"{path}: cannot read the case file ({exc})") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{path}: TOML syntax error: {exc}") from None
    except RecursionError:  # tomllib recurses once per level of [[[...]]] or {a = {b = ...}}
        raise CaseError(f"{path}: TOML syntax error: arrays or tables nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits (int() refuses it)
        raise CaseError(f"{path}: TOML syntax error: {one_line(str(exc))}") from None
    return raw


def apply_override(raw: dict, item: str, source) -> None:
    """Set ``a.b.c=value`` in the raw dict; value is parsed as TOML (a bare word is a string)."""
    try:
        _apply_override(raw, item, source)
    except CaseError as exc:  # the key comes from the command line: keep each message one line
        raise CaseError([one_line(m) for m in exc.messages]) from None


def _apply_override(raw: dict, item: str, source) -> None:
    key, sep, value = item.partition("=")
    key = key.strip()
    if not sep or not key:
        raise CaseError(f"{source}: --set {item!r}: expected key.path=value")
    try:
        parsed = tomllib.loads(f"v = {value.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        parsed = value.strip()
    except RecursionError:
        raise CaseError(f"{source}: --set {key}: the value is nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise CaseError(f"{source}: --set {key}: cannot read the value ({exc})") from None
    node = raw
    parts = key.split(".")
    for part in parts[:-1]:
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise CaseError(f"{source}: --set {key}: {part!r} is not an index of that list")
            node = node[int(part)]
        else:
            node = node.setdefault(part, {})
        if not isinstance(node, (dict, list)):
            raise CaseError(f"{source}: --set {key}: {part!r} is a value, not a table")
    last = parts[-1]
    if isinstance(node, list):
        if not last.isdigit() or int(last) >= len(node):
            raise CaseError(f"{source}: --set {key}: {last!r} is not an index of that list")
        node[int(last)] = parsed
    else:
        node[last] = parsed


def to_toml(case: Case, extra: dict | None = None) -> str:
    """The resolved case as TOML (``None`` values, which TOML cannot hold, are left out)."""
    doc = _strip_none(dataclasses.asdict(case))
    if extra:
        doc.update(extra)
    return tomli_w.dumps(doc)


def _strip_none(obj):
    if isinstance(obj, dict):
        return {k: _strip_none(v) for k, v in obj.items() if v is not None}
    if isinstance(obj, list):
        return [_strip_none(v) for v in obj]
    return obj
