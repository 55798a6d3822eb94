"""Physics switches: the case's values reach the pair loop as the paper's numbers, and a term
that is off is compiled out, not multiplied by zero or ignored.

``compute_rates`` takes each term as a typed value (``sph.terms``), ``Off()`` when off; numba
compiles one specialisation per combination of term types, and every per-pair function of
``Off`` is a constant zero that the compiler folds away. The tests check the links of that
chain: a switched-off case passes ``Off()`` (not a zero coefficient), the dispatcher holds a
specialisation whose term type is ``Off`` for it, that specialisation computes exactly what the
term with its coefficient set to zero computes (the term is absent, nothing else changes), and
its compiled code is smaller than the one with the term on (the term's code is gone).
"""
import inspect

import numba
import numpy as np
import pytest
from numba import types

from conftest import CASES, lattice
from pairloop import pair_rates
from sphwave_cli.case import load_case
from sphwave_cli.case.derived import Derived
from sphwave_cli.setup.geometry import build_scene
from sphwave_cli.solver import rates, simulation
from sphwave_cli.solver.settings import solver_settings
from sphwave_cli.solver.simulation import Simulation
from sphwave_cli.sph.diffusion import MolteniColagrossi
from sphwave_cli.sph.kernels import CubicSpline
from sphwave_cli.sph.terms import Off
from sphwave_cli.sph.wall_models import DynamicWalls

COARSE = CASES / "dambreak_coarse.toml"
PARAMS = list(inspect.signature(rates.compute_rates.py_func).parameters)
OPTIONAL = ("laminar", "artificial", "xsph", "diffusion", "tensile", "sps")
ALL_OFF = ["physics.laminar_viscosity=false", "physics.sps=false", "physics.xsph_eps=0",
           "physics.artificial_alpha=0", "physics.density_diffusion=0",
           "physics.tensile_correction=false"]
ALL_ON = ["physics.artificial_alpha=0.05", "physics.density_diffusion=0.1",
          "physics.tensile_correction=true"]  # + laminar viscosity, SPS and XSPH by default


def test_case_values_reach_the_pair_loop_as_the_papers_numbers():
    """The coarse case with the defaults: nu of water, XSPH eps = 0.03, SPS with Cs = 0.12
    (Violeau & Issa 2006, the paper) and CI = 0.0066 (Yoshizawa; SPHysics) on Delta = dx, the
    MLS filter every 30 steps (SPHysics), r0 = dx and D = 4 g H (Ritter's u_max = 2 sqrt(g H))
    for Eq. 14, gravity down; artificial viscosity, delta-SPH and the tensile correction off."""
    case = load_case(COARSE)

    def settings(c):
        return solver_settings(c, Derived.from_case(c))

    ph, st = settings(case)
    dx, g, H = 0.04, 9.81, 2.0
    assert ph.nu == 1.0e-6 and ph.xsph_eps == 0.03
    assert ph.sps == (pytest.approx((0.12 * dx) ** 2, rel=1e-12), pytest.approx(0.0066 * dx * dx, rel=1e-12))
    assert (st.density_filter, st.filter_every) == ("mls", 30)
    assert ph.repulsive == (dx, pytest.approx(4 * g * H, rel=1e-12))
    assert ph.gravity == (0.0, -g) and isinstance(ph.kernel, CubicSpline)
    assert ph.art is None and ph.diffusion is None and ph.tensile is False
    on, _ = settings(load_case(COARSE, ALL_ON))
    c, h = 100.0, 1.3 * dx
    assert on.art == (0.05, c) and on.tensile
    assert on.diffusion == MolteniColagrossi(pytest.approx(0.1 * h * c, rel=1e-12))
    off, off_st = settings(load_case(COARSE, ALL_OFF + ["physics.density_filter='none'"]))
    assert (off.nu, off.art, off.xsph_eps, off.diffusion, off.sps) == (None,) * 5
    assert off_st.filter_every == 0 and off.tensile is False


def _first_pair_loop_call(monkeypatch, overrides):
    """The arguments of the first compute_rates call a Simulation of the case makes."""
    calls = []
    real = rates.compute_rates

    def spy(*args):
        calls.append(args)
        return real(*args)

    monkeypatch.setattr(simulation, "compute_rates", spy)
    case = load_case(COARSE, overrides)
    Simulation.from_case(case, build_scene(case)).step()
    return calls[0]


@pytest.mark.parametrize("overrides, off", [(ALL_OFF, True), (ALL_ON, False)], ids=["off", "on"])
def test_switched_off_terms_get_a_specialisation_of_their_own(monkeypatch, overrides, off):
    args = _first_pair_loop_call(monkeypatch, overrides)
    assert PARAMS == ["kernel", "particles", "grid", "terms", "walls", "loads", "out"]
    terms = args[PARAMS.index("terms")]
    for name in OPTIONAL:
        assert isinstance(getattr(terms, name), Off) == off, name
    assert isinstance(args[PARAMS.index("walls")], DynamicWalls)  # the case's walls
    assert isinstance(args[PARAMS.index("loads")], Off)  # no body asks for its forces
    # the dispatcher compiled (or loaded) a specialisation for exactly these argument types,
    # with the type of Off where a term is off
    sig = tuple(rates.compute_rates.typeof_pyval(a) for a in args)
    assert sig in rates.compute_rates.signatures
    term_types = sig[PARAMS.index("terms")].types
    off_type = rates.compute_rates.typeof_pyval(Off())
    for name in OPTIONAL:
        assert (term_types[rates.Terms._fields.index(name)] == off_type) == off, name


DX, H, RHO0 = 0.01, 0.013, 1000.0


@pytest.fixture(scope="module")
def cloud():
    """A jittered, moving, compressed patch of fluid over a strip of wall."""
    rng = np.random.default_rng(21)
    x, y = lattice(14, 14, DX)
    x, y = x + rng.normal(0, 0.1 * DX, x.size), y + rng.normal(0, 0.1 * DX, x.size)
    kind = np.where(y < 2 * DX, 1, 0).astype(np.int64)
    vx, vy = rng.normal(0, 0.5, x.size), rng.normal(0, 0.5, x.size)
    rho = RHO0 * (1 + rng.normal(0, 0.01, x.size))
    pterm = 1e5 * ((rho / RHO0) ** 7 - 1) / rho ** 2
    return x, y, vx, vy, rho, kind, pterm


def _rates(cloud, nu=None, art=None, xsph=None, ddiff=None, tensile=None, sps=None):
    """One pass of the pair loop on the cloud with the given optional terms (``sps``: the
    stress arrays, with the velocity gradient accumulated alongside)."""
    x, y, vx, vy, rho, kind, pterm = cloud
    n = len(x)
    diffusion = None if ddiff is None else MolteniColagrossi(ddiff)
    return pair_rates(CubicSpline(), x, y, vx, vy, rho, kind, pterm, np.full(n, H),
                      np.full(n, RHO0 * DX * DX), nu=nu, art=art, xsph=xsph,
                      diffusion=diffusion, tensile=tensile, stress=sps, repulsive=(DX, 5.0),
                      gravity=(0.0, -9.81))


# each term is a fresh compilation of the pair loop (about 7 s cold): the four that the shipped
# models use in the default tier, the two that neither uses (artificial viscosity, the tensile
# correction) in the slow tier
@pytest.mark.parametrize("term", ["nu", "xsph", "ddiff", "sps",
                                  *(pytest.param(t, marks=pytest.mark.slow)
                                    for t in ("art", "tensile"))])
def test_a_term_that_is_off_computes_what_its_zero_coefficient_does(cloud, term):
    """None (compiled out) against the same term with its coefficient zero: the same rates to
    rounding (fastmath may contract the two specialisations differently); and the term with a
    non-zero coefficient changes them by far more, so the comparison sees the term."""
    n = len(cloud[0])
    zero = {"nu": 0.0, "art": (0.0, 100.0), "xsph": 0.0, "ddiff": 0.0,
            "tensile": (np.zeros(n), DX), "sps": (np.zeros(n), np.zeros(n), np.zeros(n))}[term]
    rng = np.random.default_rng(5)
    some = {"nu": 1e-3, "art": (0.1, 100.0), "xsph": 0.03, "ddiff": 0.1 * H * 100.0,
            "tensile": (np.abs(cloud[6]) * 0.2, DX),
            "sps": tuple(rng.normal(0, 1e-3, n) for _ in range(3))}[term]
    off, zeroed, on = _rates(cloud), _rates(cloud, **{term: zero}), _rates(cloud, **{term: some})
    changed = False
    for key in ("drho", "ax", "ay", "xvx", "xvy", "mu_max"):
        scale = np.abs(off[key]).max() + np.abs(on[key]).max()
        np.testing.assert_allclose(zeroed[key], off[key], rtol=0, atol=1e-12 * scale, err_msg=key)
        changed |= np.abs(on[key] - off[key]).max() > 1e-6 * scale
    assert changed, f"{term}: the non-zero term changed nothing"


def _float_ops(overrides):
    """Floating-point instructions in the optimised code of the stripe loop that the coarse
    case with ``overrides`` compiles (a proxy for the work per pair)."""
    import re
    case = load_case(COARSE, overrides)
    sim = Simulation.from_case(case, build_scene(case))
    sim.step()
    terms = sim._pair_terms()
    particles = rates.PairParticles(sim.x, sim.y, sim.vx, sim.vy, sim.rho, sim.vol, sim.mass,
                                    sim.h, sim.h_fluid)
    sig = tuple(rates._stripe_pairs.typeof_pyval(a) for a in (
        sim.kernel, particles, rates.pair_grid(sim.band_grid), terms, sim.walls, sim.loads, 0,
        sim.rates, 0, 0))
    # a fresh, uncached compilation of the same function (numba cannot inspect cached code)
    fresh = numba.njit(error_model="numpy", fastmath=True)(rates._stripe_pairs.py_func)
    fresh.compile(sig)
    return len(re.findall(r"= (?:fadd|fsub|fmul|fdiv)(?: fast)? ", fresh.inspect_llvm(sig)))


OPTIONS = {"laminar": "physics.laminar_viscosity=true", "sps": "physics.sps=true",
           "xsph": "physics.xsph_eps=0.03", "artificial": "physics.artificial_alpha=0.05",
           "diffusion": "physics.density_diffusion=0.1",
           "tensile": "physics.tensile_correction=true"}


# each option is a fresh compilation of the pair loop (about 3 s): two in the default tier,
# every one in the slow tier
DEFAULT_TIER_OPTIONS = ("sps", "diffusion")


@pytest.mark.parametrize("names", [
    DEFAULT_TIER_OPTIONS,
    pytest.param(tuple(n for n in OPTIONS if n not in DEFAULT_TIER_OPTIONS), marks=pytest.mark.slow),
], ids=["sps-diffusion", "the-others"])
def test_an_off_term_leaves_no_code_behind(names):
    """With every term off, the compiled stripe loop does less floating-point work than with
    any single term on: an ``Off()`` term's code is not there at all (it is not computed and
    then multiplied by zero, which would leave its instructions in place)."""
    base = ALL_OFF + ["physics.density_filter='none'"]
    off = _float_ops(base)
    for name in names:
        on = _float_ops(base + [OPTIONS[name]])
        assert on > off, f"{name}: {on} floating-point instructions on, {off} off"
