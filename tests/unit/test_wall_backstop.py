"""boundary.repulsive: the Eq. 14 force as a backstop at adami walls (issue 19), on in the
wave model with range 0.75 dx; dynamic walls keep theirs at dx."""
import pytest

from conftest import CASES
from sphwave_cli.case import load_case
from sphwave_cli.case.derived import ADAMI_REPULSIVE_R0, Derived
from sphwave_cli.errors import CaseError
from sphwave_cli.solver.settings import solver_settings


def terms(path, sets=()):
    case = load_case(path, list(sets))
    derived = Derived.from_case(case)
    return case, derived, solver_settings(case, derived)[0]


def test_defaults_by_wall_model():
    dx = 0.04
    _, d, t = terms(CASES / "dambreak_coarse.toml")  # dynamic walls: as before
    assert t.repulsive == (pytest.approx(dx), pytest.approx(4 * 9.81 * 2.0))
    _, d, t = terms(CASES / "dambreak_coarse.toml", ["boundary.model=adami"])
    assert t.repulsive is None  # adami alone: pressure only
    case, d, t = terms(CASES / "dambreak_coarse.toml", ["model=wave"])
    assert case.boundary.repulsive is True
    assert t.repulsive == (pytest.approx(ADAMI_REPULSIVE_R0 * dx), pytest.approx(4 * 9.81 * 2.0))
    _, d, t = terms(CASES / "dambreak_coarse.toml", ["model=wave", "boundary.repulsive=false"])
    assert t.repulsive is None
    _, d, t = terms(CASES / "dambreak_coarse.toml", ["boundary.repulsive=false"])
    assert t.repulsive is None  # dynamic walls without the force
    _, d, t = terms(CASES / "regular_wave.toml")  # a shipped wave case
    assert t.repulsive[0] == pytest.approx(0.75 * 0.025)


def test_r0_and_D_need_the_force_on():
    case, _, t = terms(CASES / "dambreak_coarse.toml", ["model=wave", "boundary.r0=0.02"])
    assert t.repulsive[0] == pytest.approx(0.02)
    with pytest.raises(CaseError, match=r"boundary\.D: the repulsive force of Eq\. 14 belongs "
                       r"to boundary\.model = .dynamic. or boundary\.repulsive = true"):
        load_case(CASES / "dambreak_coarse.toml", ["boundary.model=adami", "boundary.D=1.0"])
