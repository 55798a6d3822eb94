"""The mutation catalogue (scripts/mutation_check.py) stays runnable as the code changes: each
mutation's text is found exactly once in its file, so every mutation still breaks what it names
(a mutation whose text has moved would abort the check, or silently mutate nothing)."""
import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _catalogue():
    spec = importlib.util.spec_from_file_location("mutation_check",
                                                  ROOT / "scripts" / "mutation_check.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while it loads
    try:
        spec.loader.exec_module(module)
    finally:
        sys.modules.pop(spec.name, None)
    return module


CATALOGUE = _catalogue()


@pytest.mark.parametrize("mutation", CATALOGUE.MUTATIONS, ids=lambda m: m.name)
def test_each_mutation_finds_its_text_once(mutation):
    source = (ROOT / mutation.path).read_text()
    assert source.count(mutation.old) == 1, f"{mutation.path}: the text is not there once"
    assert mutation.new != mutation.old
    for test in mutation.tests:
        assert (ROOT / test).is_file(), test


def test_mutation_names_are_unique():
    names = [m.name for m in CATALOGUE.MUTATIONS]
    assert len(names) == len(set(names))
