"""plan_scene: the bulb (the paper's Example 1) from Python gives the CLI's report."""

import json
import math
import re
import subprocess

import numpy as np
import pytest

import grasplan
from conftest import EXAMPLES, run_cli, without_timing

BULB = EXAMPLES / "bulb.toml"


@pytest.fixture(scope="module")
def bulb():
    return grasplan.plan_scene(BULB)


@pytest.fixture(scope="module")
def bulb_all_q():
    return grasplan.plan_scene(BULB, all_q=True, threads=2)


@pytest.fixture(scope="module")
def cli_bulb(cli):
    return run_cli(cli, "plan", str(BULB))


def test_bulb_report_is_the_clis_bit_for_bit(bulb, cli_bulb):
    # json parses each number from its shortest round-trip text: equal values are equal bits.
    assert without_timing(json.loads(bulb.report_json())) == without_timing(cli_bulb)


def test_bulb_report_with_all_q_is_the_clis_with_all_q(cli, bulb_all_q):
    cli_report = run_cli(cli, "plan", str(BULB), "--all-q")
    assert without_timing(json.loads(bulb_all_q.report_json())) == without_timing(cli_report)


def _timing_blanked(text: str) -> str:
    # The phase times are the only values that differ between runs.
    return re.sub(r'("(feasible|optimum|cross|total)_s": )[0-9.e+-]+', r"\1T", text)


def test_report_text_is_plan_json_text_byte_for_byte(cli, bulb):
    out = subprocess.run(
        [str(cli), "plan", str(BULB), "--json"], check=True, capture_output=True, text=True
    ).stdout
    assert _timing_blanked(bulb.report_json()) == _timing_blanked(out)
    assert _timing_blanked(out) != out


def test_bulb_optimum_q_equals_the_clis_exactly(bulb, cli_bulb):
    for task in cli_bulb["tasks"]:
        opt = bulb.optimum(task["name"])
        assert opt.grasp == task["optimum"]["grasp"]
        assert opt.q == task["optimum"]["q"]
        assert opt.critical_index == task["optimum"]["critical"]["index"]
        assert opt.critical_time == task["optimum"]["critical"]["time"]


def test_bulb_optima_are_the_papers_placements(bulb, cli_bulb):
    # Task a: φ = 0, ψ = π, θ = 0; task b: φ = ψ = θ = 0 (the paper's Fig. 4).
    placement = {g["id"]: g["placement"] for g in cli_bulb["grasps"]}
    a, b = bulb.optima["a"], bulb.optima["b"]
    assert placement[a.grasp] == {"set": "sphere S", "phi": 0.0, "psi": math.pi, "theta": 0.0}
    assert placement[b.grasp] == {"set": "sphere S", "phi": 0.0, "psi": 0.0, "theta": 0.0}
    assert bulb.feasible_count == 216 == len(bulb.grasps)


def test_the_cross_table_is_the_reports(bulb, cli_bulb):
    want = {row["optimum_of"]: row["q"] for row in cli_bulb["cross"]}
    assert bulb.cross == want
    # Each task's own optimum on the diagonal; task b's optimum exceeds the bounds under a.
    assert bulb.cross["a"]["a"] == bulb.optimum("a").q
    assert bulb.cross["b"]["a"] > 1 > bulb.cross["a"]["a"]


def test_the_result_does_not_depend_on_the_threads(bulb):
    one = grasplan.plan_scene(BULB, threads=1)
    assert without_timing(json.loads(one.report_json())) == without_timing(
        json.loads(bulb.report_json())
    )


def test_q_by_grasp_is_the_reports_with_nan_where_a_grasp_cannot_hold(bulb_all_q):
    report = json.loads(bulb_all_q.report_json())
    for task in report["tasks"]:
        q = bulb_all_q.q_by_grasp(task["name"])
        assert q.shape == (216,) and q.dtype == np.float64
        want = np.array([np.nan if v is None else v for v in task["q_by_grasp"]])
        np.testing.assert_array_equal(q, want)
        # The optimum is the least Q.
        assert np.nanargmin(q) == task["optimum"]["grasp"]
        assert np.nanmin(q) == task["optimum"]["q"]


def test_q_by_grasp_needs_all_q(bulb):
    with pytest.raises(grasplan.InputError) as e:
        bulb.q_by_grasp("a")
    assert e.value.field == "all_q"


def test_an_unknown_task_is_named(bulb):
    with pytest.raises(grasplan.InputError, match='no task "c"') as e:
        bulb.optimum("c")
    assert e.value.field == "task"


def test_grasp_contacts_are_the_reports_contacts(bulb, cli_bulb):
    for g, gr in zip(bulb.grasps, cli_bulb["grasps"]):
        assert g.id == gr["id"]
        assert g.contact_names == [c["by"] for c in gr["contacts"]]
        np.testing.assert_array_equal(g.positions, [c["position"] for c in gr["contacts"]])
        # The criterion's normals are the reported ones renormalised (to the last bit).
        np.testing.assert_allclose(
            g.normals, [c["normal"] for c in gr["contacts"]], rtol=0, atol=4e-16
        )
        assert g.positions.shape == g.normals.shape == (4, 3)
        # Fingertips take the scene's basis (NaN); the palm its printed frame.
        assert np.isnan(g.tangents[:3]).all()
        np.testing.assert_array_equal(g.tangents[3], gr["contacts"][3]["tangents"])


def test_task_samples_are_the_scenes(bulb):
    w = bulb.wrenches("a")
    t = bulb.sample_times("a")
    assert w.shape == (500, 6) and t.shape == (500,)
    # t_k = k·T/K with T = 5 s; f_x = 0.5 cos(2.4πt) + 10.
    np.testing.assert_allclose(t, np.arange(500) * 5 / 500, rtol=0, atol=1e-15)
    np.testing.assert_allclose(w[:, 0], 0.5 * np.cos(2.4 * np.pi * t) + 10, rtol=1e-14)


def test_the_optimums_contacts_evaluated_again_give_its_q(bulb):
    s = bulb.settings
    for name in bulb.task_names:
        opt = bulb.optimum(name)
        g = bulb.grasps[opt.grasp]
        got = grasplan.evaluate_contacts(
            g.positions,
            g.normals,
            bulb.wrenches(name),
            mu=s["mu"],
            f_max=s["f_max"],
            model=s["contact_model"],
            edges=s["edges"],
            tangent_basis=s["tangent_basis"],
            tangents=g.tangents,
        )
        assert got.holds
        assert got.critical_index == opt.critical_index
        assert got.q == pytest.approx(opt.q, rel=1e-12)
        assert np.nanmax(got.sigmas) == got.q


def test_the_exact_cone_along_the_trajectory_gives_the_q_of_every_sample(bulb):
    # With the times, the rows are a trajectory and the exact cone skips samples proven
    # below Q; without, every sample is solved.
    g = bulb.grasps[bulb.optimum("a").grasp]
    kw = dict(mu=0.2, f_max=10.0, model="exact", tangent_basis="paper", tangents=g.tangents)
    along = grasplan.evaluate_contacts(
        g.positions, g.normals, bulb.wrenches("a"), times=bulb.sample_times("a"), **kw
    )
    every = grasplan.evaluate_contacts(g.positions, g.normals, bulb.wrenches("a"), **kw)
    assert along.q == pytest.approx(every.q, rel=1e-9)
    assert along.critical_index == every.critical_index
    # The exact cone holds more than its inscribed pyramid.
    assert along.q < bulb.optimum("a").q


def test_threads_must_be_positive():
    with pytest.raises(grasplan.InputError) as e:
        grasplan.plan_scene(BULB, threads=0)
    assert e.value.field == "threads"
