"""evaluate_contacts: analytic contact sets, and the CLI's `quality --contacts`."""

import math

import numpy as np
import pytest

import grasplan
from conftest import EXAMPLES, run_cli

F_MAX = 10.0

# The six face centres of the cube |x|, |y|, |z| ≤ 1 with inward normals.
FACES = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)


def test_frictionless_face_contacts_hold_forces_through_the_centre():
    # A force F along an axis through the centre is pushed back by the one face contact
    # whose inward normal is −F/|F|: σ_min = |F| / f_max.
    w = np.zeros((5, 6))
    w[:, 0] = [1.0, -2.0, 0.5, 3.0, -1.0]
    w[2, 2] = 4.0  # sample 2: (0.5, 0, 4): σ = max(0.5, 4) / f_max
    got = grasplan.evaluate_contacts(FACES, -FACES, w, mu=0.0, f_max=F_MAX, model="frictionless")
    assert got.holds
    np.testing.assert_allclose(got.sigmas, [0.1, 0.2, 0.4, 0.3, 0.1], rtol=1e-12)
    assert got.q == pytest.approx(0.4, rel=1e-12)
    assert got.critical_index == 2
    assert got.first_failing_index is None


def test_a_moment_that_face_centre_normals_cannot_make_cannot_be_held():
    # Every normal force passes through the centre: no moment can be equilibrated.
    w = np.zeros((4, 6))
    w[:, 2] = 1.0
    w[2, 3] = 0.1
    got = grasplan.evaluate_contacts(FACES, -FACES, w, mu=0.0, f_max=F_MAX, model="frictionless")
    assert not got.holds and got.q is None and got.critical_index is None
    assert got.first_failing_index == 2
    s = got.sigmas
    assert np.isnan(s[2]) and not np.isnan(s[[0, 1, 3]]).any()
    np.testing.assert_allclose(s[[0, 1, 3]], 0.1, rtol=1e-12)


# Two fingertips squeezing at (±1, 0, 0) hold a weight W along −z by friction alone:
# by symmetry of the moments each carries W/2 tangentially, so each normal force is
# W / (2 μ_eff) with μ_eff the pyramid's reach along z.
POS = np.array([[1.0, 0, 0], [-1.0, 0, 0]])
NRM = -POS
# (o, t) with o × t = n, t = ∓z: an edge of every pyramid of 4h edges lies along ±t.
TAN = np.array([[[0, 1, 0], [0, 0, -1]], [[0, -1, 0], [0, 0, -1]]], float)
W = 1.5
MU = 0.4


def squeeze(**kw):
    w = np.array([[0, 0, -W, 0, 0, 0]], float)
    return grasplan.evaluate_contacts(POS, NRM, w, mu=MU, f_max=F_MAX, tangents=TAN, **kw)


def test_a_squeeze_along_a_pyramid_edge_reaches_mu():
    assert squeeze(edges=4).q == pytest.approx(W / (2 * MU * F_MAX), rel=1e-12)


def test_a_squeeze_between_two_edges_reaches_mu_cos_half_the_edge_angle():
    # l = 10: the edges at 72° and 108° from o straddle t (90°): reach μ cos(π/10).
    got = squeeze(edges=10)
    assert got.q == pytest.approx(W / (2 * MU * math.cos(math.pi / 10) * F_MAX), rel=1e-12)
    # The default model is the paper's, l = 10.
    assert squeeze().q == got.q


def test_the_exact_cone_reaches_mu_in_every_direction():
    assert squeeze(model="exact").q == pytest.approx(W / (2 * MU * F_MAX), rel=1e-7)


def test_soft_fingers_twist_by_their_torsion_coefficient():
    # A moment M about the squeeze axis: each contact twists by at most γ f_n, so
    # f_n = M / (2γ); point contacts cannot make it at all.
    m, gamma = 0.3, 0.5
    w = np.array([[0, 0, 0, m, 0, 0]], float)
    soft = grasplan.evaluate_contacts(
        POS, NRM, w, mu=MU, f_max=F_MAX, model="soft_finger", torsion_coefficient=gamma
    )
    assert soft.q == pytest.approx(m / (2 * gamma * F_MAX), rel=1e-12)
    point = grasplan.evaluate_contacts(POS, NRM, w, mu=MU, f_max=F_MAX)
    assert not point.holds and point.first_failing_index == 0


def test_mu_and_f_max_may_be_given_per_contact():
    w = np.array([[0, 0, -W, 0, 0, 0]], float)
    one = squeeze(edges=4)
    per = grasplan.evaluate_contacts(
        POS, NRM, w, mu=[MU, MU], f_max=np.full(2, F_MAX), tangents=TAN, edges=4
    )
    assert per.q == one.q


def test_the_bulb_contacts_file_gives_the_clis_quality_exactly(cli):
    tomllib = pytest.importorskip("tomllib")
    path = EXAMPLES / "contacts" / "bulb_grasp_a.toml"
    spec = tomllib.loads(path.read_text())
    c = spec["contact"]
    tangents = np.full((len(c), 2, 3), np.nan)
    for i, ci in enumerate(c):
        if "o" in ci:
            tangents[i] = [ci["o"], ci["t"]]
    # The file's task a is the bulb scene's task a.
    wrenches = grasplan.plan_scene(EXAMPLES / "bulb.toml").wrenches("a")
    got = grasplan.evaluate_contacts(
        [ci["position"] for ci in c],
        [ci["normal"] for ci in c],
        wrenches,
        mu=[ci["mu"] for ci in c],
        f_max=[ci["f_max"] for ci in c],
        model=spec["model"],
        edges=spec["edges"],
        tangent_basis=spec["tangent_basis"],
        tangents=tangents,
    )
    want = run_cli(cli, "quality", "--contacts", str(path))["tasks"][0]
    assert want["task"] == "a" and want["holds"]
    assert got.q == want["q"]
    assert got.critical_index == want["critical"]["index"]


# Bad input: an InputError naming the argument, never a crash.
GOOD = dict(positions=POS, normals=NRM, wrenches=np.zeros((3, 6)))


@pytest.mark.parametrize(
    "change, field, message",
    [
        (dict(positions=np.zeros((2, 2))), "positions", r"shape \(n, 3\), got \(2, 2\)"),
        (dict(positions=np.zeros((0, 3))), "positions", "at least one contact"),
        (dict(normals=NRM[:1]), "normals", r"shape \(2, 3\), got \(1, 3\)"),
        (dict(normals=2 * NRM), "normals", "unit vector"),
        (dict(positions=[[1, 0, np.nan], [-1, 0, 0]]), "positions", "non-finite"),
        (dict(positions=[[1, 0, 0], [-np.inf, 0, 0]]), "positions", "non-finite"),
        (dict(wrenches=np.zeros((3, 5))), "wrenches", r"shape \(n, 6\)"),
        (dict(wrenches=np.zeros((0, 6))), "wrenches", "at least one wrench"),
        (dict(wrenches=np.full((2, 6), np.nan)), "wrenches", "row 0 has a non-finite"),
        (dict(wrenches=np.full((2, 6), 1e300)), "wrenches", "beyond"),
        (dict(positions=np.ones((2, 3), bool)), "positions", "real numbers, got dtype"),
        (dict(positions=[["a", "b", "c"]] * 2), "positions", "real numbers"),
        (dict(positions=[[1, 0, 0], [1, 0]]), "positions", "cannot be read as an array"),
        (dict(model="coulomb"), "model", "expected linearized, exact, frictionless or soft_finger"),
        (dict(model="exact", edges=10), "edges", "applies to"),
        (dict(edges=2), "edges", "at least 3 edges"),
        (dict(edges=100_000), "edges", "limit"),
        (dict(tangent_basis="world"), "tangent_basis", "paper or centroid"),
        (dict(model="soft_finger", torsion_coefficient=-1.0), "torsion_coefficient", "torsion"),
        (dict(model="soft_finger", edges=2, torsion_coefficient=1.0), "edges", "3 edges"),
        (dict(torsion_coefficient=1.0), "torsion_coefficient", "soft_finger"),
        (dict(mu=-0.1), "mu", "friction"),
        (dict(mu=[0.1, 0.2, 0.3]), "mu", r"shape \(2,\)"),
        (dict(f_max=0.0), "f_max", "positive"),
        (dict(tangents=np.zeros((2, 2, 3))), "tangents", "unit"),
        (dict(tangents=np.zeros((2, 3))), "tangents", r"shape \(2, 2, 3\)"),
        (dict(times=np.zeros(2)), "times", r"shape \(3,\)"),
        (dict(times=[0, np.nan, 1]), "times", "non-finite"),
    ],
)
def test_bad_input_raises_input_error_naming_the_argument(change, field, message):
    args = {**GOOD, **change}
    kw = {k: args.pop(k) for k in list(args) if k not in ("positions", "normals", "wrenches")}
    kw.setdefault("mu", MU)
    kw.setdefault("f_max", F_MAX)
    with pytest.raises(grasplan.InputError, match=message) as e:
        grasplan.evaluate_contacts(args["positions"], args["normals"], args["wrenches"], **kw)
    assert e.value.field == field
    assert f"`{field}`" in str(e.value)
