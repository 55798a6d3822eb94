"""Sweep files: a base case, parameters with lists of values, explicit cases; one folder each.

A sweep file is TOML::

    base = "../cases/dambreak_coarse.toml"   # the base case, relative to this file
    out = "../out/dx_ladder"                 # output folder (default: out/<file stem>)
    threads = 1                              # threads per case

    [set]                                    # the same for every case (--set style keys)
    end_time = 0.5
    "output.snapshots" = false

    [parameters]                             # the Cartesian product of these lists,
    "particles.dx" = [0.1, 0.05, 0.04]       # the last key varying fastest
    "physics.density_filter" = ["mls", "none"]

    [[cases]]                                # plus explicit cases, for irregular designs
    label = "fine_c63"                       # optional: the folder name
    base = "../cases/dambreak.toml"          # optional: another base case
    set = { "particles.dx" = 0.02, "fluid.c" = 63.0 }

    [cluster]                                # optional: start workers as batch jobs
    kind = "slurm"                           # (dask-jobqueue; see sweep/engine.py)

Keys are the ``--set`` paths of the case schema, quoted (``"particles.dx"``) or as TOML
dotted keys (``particles.dx``): both mean the same. Every case is checked by the case loader
(``load_case`` with its overrides) before anything runs; a problem is one line naming the sweep
file and the key, exit code 2.

Each case runs in its own folder under ``out``, named from its varying parameters
(``dx-0.05__density_filter-none``), or from its label; a name longer than ``NAME_LIMIT``
characters is cut and ends in a hash of the parameters.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import tomli_w

from sphwave_cli.errors import CaseError

TOP_KEYS = ("base", "out", "threads", "set", "parameters", "cases", "cluster")
CASE_KEYS = ("base", "label", "set")
NAME_LIMIT = 64          # longest folder name before it is cut and hashed
HASH_CHARS = 8
_SAFE = re.compile(r"[^A-Za-z0-9._-]+")
_LABEL = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*")


class SweepFileError(CaseError):
    """The sweep file (or a case it makes) is invalid: one line naming the file and the key."""


@dataclass
class SweepCase:
    """One case of a sweep: a base case file and its ``--set`` overrides.

    ``params`` are the values that vary across the sweep (folder name, summary columns);
    ``fixed`` the values every case shares. Values are Python values as TOML reads them.
    """
    base: Path
    params: dict
    fixed: dict = field(default_factory=dict)
    label: str | None = None
    name: str = ""           # the folder name, given by ``assign_names``
    where: str = ""          # where in the sweep file the case comes from, for messages

    def overrides(self) -> list[str]:
        """``key=value`` strings for ``sphwave run --set`` (the value as TOML text)."""
        return [f"{k}={toml_value(v)}" for k, v in {**self.fixed, **self.params}.items()]

    def load(self):
        """The validated ``Case`` (raises ``CaseError``)."""
        from sphwave_cli.case import load_case

        return load_case(self.base, self.overrides())

    def identity(self) -> str:
        """The case as canonical JSON: base file and every override."""
        return json.dumps({"base": str(self.base), "set": {**self.fixed, **self.params}},
                          sort_keys=True, default=str)


@dataclass
class Sweep:
    """A planned set of cases: where they go, how many threads each, how they run."""
    out: Path
    cases: list[SweepCase]
    threads: int = 1
    source: str = "<sweep>"
    cluster: dict | None = None

    @property
    def param_keys(self) -> list[str]:
        """Every varying key, in the order the cases first name them."""
        keys: dict[str, None] = {}
        for c in self.cases:
            keys.update(dict.fromkeys(c.params))
        return list(keys)

    @property
    def bases(self) -> list[Path]:
        return list(dict.fromkeys(c.base for c in self.cases))


# ------------------------------------------------------------------------------------ values

def toml_value(value) -> str:
    """A value as TOML text (what ``--set key=TEXT`` reads back to the same value)."""
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {toml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return tomli_w.dumps({"v": value}).partition("=")[2].strip()


def _toml_key(key: str) -> str:
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key)


def _name_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list):
        return "-".join(_name_value(v) for v in value)
    if isinstance(value, dict):
        return "-".join(f"{k}-{_name_value(v)}" for k, v in value.items())
    return str(value)


def flatten(table: dict, prefix: str = "") -> dict:
    """``{"particles": {"dx": x}}`` and ``{"particles.dx": x}`` -> ``{"particles.dx": x}``;
    raises ``ValueError`` naming a key given both ways."""
    out: dict = {}
    for key, value in table.items():
        path = f"{prefix}.{key}" if prefix else key
        items = flatten(value, path).items() if isinstance(value, dict) else [(path, value)]
        for k, v in items:
            if k in out:
                raise ValueError(k)
            out[k] = v
    return out


# ------------------------------------------------------------------------------------ names

def assign_names(cases: list[SweepCase], source: str, main_base: Path | None = None) -> None:
    """Give each case its folder name: its label, else ``leaf-value`` pairs of its varying
    parameters joined by ``__`` (the full key where two keys share a leaf), prefixed by its
    base file's stem when that is not ``main_base`` (default: the first case's); names past
    ``NAME_LIMIT`` or shared by different cases end in a hash of the case."""
    leaves: dict[str, set] = {}
    for c in cases:
        for k in c.params:
            leaves.setdefault(k.rsplit(".", 1)[-1], set()).add(k)
    if main_base is None:
        main_base = cases[0].base if cases else None
    seen: dict[str, SweepCase] = {}
    names = []
    for c in cases:
        if c.label is not None:
            names.append(c.label)
            continue
        parts = [f"{k if len(leaves[k.rsplit('.', 1)[-1]]) > 1 else k.rsplit('.', 1)[-1]}-"
                 f"{_name_value(v)}" for k, v in c.params.items()]
        if c.base != main_base or not parts:
            parts.insert(0, c.base.stem)
        names.append(_SAFE.sub("-", "__".join(parts)))
    counts: dict[str, int] = {}
    for n in names:
        counts[n] = counts.get(n, 0) + 1
    for c, n in zip(cases, names):
        if c.label is None and (len(n) > NAME_LIMIT or counts[n] > 1):
            digest = hashlib.sha1(c.identity().encode()).hexdigest()[:HASH_CHARS]
            n = f"{n[:NAME_LIMIT - HASH_CHARS - 1]}-{digest}"
        if n in seen:
            other = seen[n]
            if other.identity() == c.identity():
                raise SweepFileError(f"{source}: {c.where}: the same case as {other.where} "
                                     f"(folder {n})")
            raise SweepFileError(f"{source}: {c.where}: label {n!r} is used twice (also by "
                                 f"{other.where})")
        seen[n] = c
        c.name = n
        c.where = c.where or f"case {n}"


# ------------------------------------------------------------------------------------ reading

def load_sweep(path, out=None, validate=True) -> Sweep:
    """Read and check a sweep file; ``out`` replaces the file's output folder. Raises
    ``SweepFileError`` with one line naming the file and the key."""
    path = Path(path)
    src = str(path)
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SweepFileError(f"{src}: no such sweep file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SweepFileError(f"{src}: cannot read the sweep file ({exc})") from None
    except tomllib.TOMLDecodeError as exc:
        raise SweepFileError(f"{src}: TOML syntax error: {exc}") from None
    here = path.resolve().parent
    for key in doc:
        if key not in TOP_KEYS:
            raise SweepFileError(f"{src}: {key}: unknown key; allowed: {', '.join(TOP_KEYS)}")
    if "base" not in doc:
        raise SweepFileError(f"{src}: base: missing; the base case file (relative to the sweep file)")
    base = _path(doc["base"], here, src, "base")
    threads = doc.get("threads", 1)
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise SweepFileError(f"{src}: threads: must be an integer >= 1, got {threads!r}")
    if out is not None:
        out_dir = Path(out).resolve()
    elif "out" in doc:
        out_dir = _path(doc["out"], here, src, "out")
    else:
        out_dir = (Path("out") / path.stem).resolve()
    fixed = _table(doc, "set", src)
    params = _table(doc, "parameters", src)
    for key, values in params.items():
        where = f"parameters.{_toml_key(key)}"
        if not isinstance(values, list):
            raise SweepFileError(f"{src}: {where}: must be a list of values, got "
                                 f"{toml_value(values)} (a single value goes in [set])")
        if not values:
            raise SweepFileError(f"{src}: {where}: empty list; give at least one value")
        if key in fixed:
            raise SweepFileError(f"{src}: {where}: also given in [set]; give it in one place")
        if len({toml_value(v) for v in values}) < len(values):
            raise SweepFileError(f"{src}: {where}: a value is listed twice")
    cases = []
    keys = list(params)
    for i, combo in enumerate(itertools.product(*(params[k] for k in keys)) if keys else []):
        cases.append(SweepCase(base, dict(zip(keys, combo)), fixed,
                               where="parameters (" + ", ".join(
                                   f"{k} = {toml_value(v)}" for k, v in zip(keys, combo)) + ")"))
    explicit = doc.get("cases", [])
    if not isinstance(explicit, list) or not all(isinstance(c, dict) for c in explicit):
        raise SweepFileError(f"{src}: cases: must be an array of tables ([[cases]])")
    for i, entry in enumerate(explicit):
        where = f"cases[{i}]"
        for key in entry:
            if key not in CASE_KEYS:
                raise SweepFileError(f"{src}: {where}.{key}: unknown key; allowed: "
                                     f"{', '.join(CASE_KEYS)} (case keys go in {where}.set)")
        case_base = _path(entry["base"], here, src, f"{where}.base") if "base" in entry else base
        label = entry.get("label")
        if label is not None and (not isinstance(label, str) or not _LABEL.fullmatch(label)):
            raise SweepFileError(f"{src}: {where}.label: must be a folder name of letters, "
                                 f"digits, '.', '_' and '-', got {label!r}")
        values = _table(entry, "set", src, where=f"{where}.set")
        for key in values:
            if key in fixed:
                raise SweepFileError(f"{src}: {where}.set.{_toml_key(key)}: also given in [set]; "
                                     "give it in one place")
        cases.append(SweepCase(case_base, values, fixed, label=label, where=where))
    if not cases:
        raise SweepFileError(f"{src}: parameters: the sweep has no cases; give [parameters] "
                             "lists or [[cases]]")
    cluster = doc.get("cluster")
    if cluster is not None and not isinstance(cluster, dict):
        raise SweepFileError(f"{src}: cluster: must be a table")
    assign_names(cases, src, base)
    sweep = Sweep(out_dir, cases, threads, src, cluster)
    if validate:
        check_cases(sweep)
    return sweep


def _path(value, here: Path, src: str, key: str) -> Path:
    if not isinstance(value, str) or not value:
        raise SweepFileError(f"{src}: {key}: must be a path (a string), got {value!r}")
    p = Path(value).expanduser()
    return (p if p.is_absolute() else here / p).resolve()


def _table(doc: dict, key: str, src: str, where: str | None = None) -> dict:
    where = where or key
    value = doc.get(key, {})
    if not isinstance(value, dict):
        raise SweepFileError(f"{src}: {where}: must be a table of --set keys, got "
                             f"{toml_value(value)}")
    try:
        return flatten(value)
    except ValueError as exc:
        raise SweepFileError(f"{src}: {where}: key {exc} is given twice (quoted and dotted)") from None


def check_cases(sweep: Sweep) -> list:
    """Load every case through the case loader; the first problem becomes one line naming the
    sweep file, the sweep key and value that caused it, and the case loader's message.
    Returns the loaded ``Case`` objects."""
    loaded = []
    for c in sweep.cases:
        try:
            loaded.append(c.load())
        except CaseError as exc:
            raise SweepFileError(_case_message(sweep, c, exc.messages[0])) from None
    return loaded


def _case_message(sweep: Sweep, c: SweepCase, message: str) -> str:
    text = message
    prefix = f"{c.base}: "
    if text.startswith(prefix):
        text = f"{c.base.name}: {text[len(prefix):]}"
    for key, value in {**c.params, **c.fixed}.items():
        if f": {key}:" in message or f"--set {key}" in message or f": {key} " in message:
            table = ("set" if key in c.fixed else "parameters" if c.where.startswith("parameters")
                     else f"{c.where}.set")
            return f"{sweep.source}: {table}.{_toml_key(key)} = {toml_value(value)}: {text}"
    return f"{sweep.source}: {c.where}: {text}"
