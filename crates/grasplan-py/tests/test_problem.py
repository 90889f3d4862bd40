"""grasplan.Problem: a scene's problem changed in code (a mesh built in numpy, tasks from
arrays, explicit hand poses, a URDF hand) and planned, with a progress callback."""

import json

import numpy as np
import pytest

import grasplan
from grasplan import batch
from conftest import EXAMPLES, without_timing

BULB = EXAMPLES / "bulb.toml"
TEMPLATE = EXAMPLES / "batch" / "template.toml"
MESHES = EXAMPLES / "batch" / "meshes"


def read_obj(path):
    """The vertices and triangles of a plain OBJ file (`v` and `f` lines), read here, not
    by the library."""
    v, f = [], []
    for line in path.read_text().splitlines():
        parts = line.split()
        if parts and parts[0] == "v":
            v.append([float(x) for x in parts[1:4]])
        elif parts and parts[0] == "f":
            f.append([int(x.split("/")[0]) - 1 for x in parts[1:4]])
    return np.array(v), np.array(f)


@pytest.fixture(scope="module")
def bulb_plan():
    return grasplan.plan_scene(BULB, threads=2)


def test_a_scenes_problem_plans_as_plan_scene(bulb_plan):
    problem = grasplan.Problem.from_scene(BULB)
    assert problem.name == bulb_plan.scene and problem.length_unit == "mm"
    plan = problem.plan(threads=2)
    assert without_timing(json.loads(plan.report_json())) == without_timing(
        json.loads(bulb_plan.report_json())
    )


def test_a_mesh_built_in_numpy_plans_as_the_same_mesh_from_its_file():
    vertices, faces = read_obj(MESHES / "lblock_0.obj")
    problem = grasplan.Problem.from_mesh(TEMPLATE, grasplan.Mesh(vertices, faces), name="lblock_0")
    assert problem.part_count > 1  # an L: decomposed into convex parts
    plan = problem.plan(threads=2)
    items = {it.name: it for it in batch.folder(TEMPLATE, MESHES)}
    row, text = batch.plan_item(items["lblock_0"])
    from_file = without_timing(json.loads(text))
    from_arrays = without_timing(json.loads(plan.report_json()))
    assert from_arrays["meshes"][0]["file"] == "<arrays>"
    for r in (from_file, from_arrays):
        for m in r["meshes"]:
            m.pop("file")
    assert from_arrays == from_file
    assert plan.feasible_count == row["feasible"] > 0


def test_a_box_made_in_numpy_has_feasible_grasps_and_optima():
    h = np.array([30.0, 20.0, 15.0])
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    # The 12 triangles of the box, counter-clockwise seen from outside.
    faces = np.array(
        [
            [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
            [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
        ]
    )
    mesh = grasplan.Mesh(corners, faces)
    assert mesh.is_closed and mesh.volume == pytest.approx(np.prod(2 * h))
    plan = grasplan.Problem.from_mesh(TEMPLATE, mesh, name="box").plan(threads=2)
    assert plan.feasible_count > 0
    lift = plan.optimum("lift")
    assert lift is not None and 0 < lift.q < np.inf


def test_tasks_from_arrays_give_the_scenes_optima(bulb_plan):
    problem = grasplan.Problem.from_scene(BULB).without_tasks()
    assert problem.task_names == []
    for name in bulb_plan.task_names:
        times = bulb_plan.sample_times(name)
        problem = problem.with_task(
            name, bulb_plan.wrenches(name), times=None if np.isnan(times).all() else times
        )
    plan = problem.plan(threads=2)
    for name in bulb_plan.task_names:
        want, got = bulb_plan.optimum(name), plan.optimum(name)
        assert (got.grasp, got.q, got.critical_index) == (want.grasp, want.q, want.critical_index)


def test_explicit_poses_of_the_grasps_give_the_same_grasps_and_optima(bulb_plan):
    # One pose per placement that has a grasp (a placement may give several grasps; at the
    # sphere's pole several placements have one pose, and each counts).
    placements = [
        json.dumps(g["placement"], sort_keys=True)
        for g in json.loads(bulb_plan.report_json())["grasps"]
    ]
    first = [i for i, p in enumerate(placements) if p not in placements[:i]]
    poses = np.array([bulb_plan.grasps[i].hand_pose for i in first])
    problem = grasplan.Problem.from_scene(BULB).without_placements().with_poses("grasps", poses)
    assert problem.placement_sets == ["grasps"]
    plan = problem.plan(threads=2)
    assert plan.feasible_count == bulb_plan.feasible_count
    for name in bulb_plan.task_names:
        want, got = bulb_plan.optimum(name), plan.optimum(name)
        assert got.q == pytest.approx(want.q, rel=1e-9)
        np.testing.assert_allclose(
            plan.grasps[got.grasp].positions, bulb_plan.grasps[want.grasp].positions, atol=1e-9
        )


def test_a_pose_off_the_surface_is_an_input_error_naming_the_pose(bulb_plan):
    pose = bulb_plan.grasps[0].hand_pose.copy()
    pose[:3, 3] += 5.0 * pose[:3, 2]  # the palm 5 mm along its normal
    problem = grasplan.Problem.from_scene(BULB).without_placements().with_poses("off", pose[None])
    with pytest.raises(grasplan.InputError, match="pose = 0"):
        problem.plan()


@pytest.mark.parametrize(
    "poses, message",
    [
        (np.zeros((2, 3, 4)), "shape"),
        (np.eye(4)[None] * 2.0, "bottom row"),
        (np.array([np.diag([1.0, 1.0, -1.0, 1.0])]), "not a rotation"),
        (np.full((1, 4, 4), np.nan), "non-finite"),
        (np.zeros((0, 4, 4)), "at least one pose"),
    ],
)
def test_bad_poses_raise_input_errors_naming_the_argument(poses, message):
    problem = grasplan.Problem.from_scene(BULB)
    with pytest.raises(grasplan.InputError, match=message) as e:
        problem.with_poses("bad", poses)
    assert e.value.field == "poses"


def test_problem_errors_name_their_fields():
    problem = grasplan.Problem.from_scene(BULB)
    with pytest.raises(grasplan.InputError) as e:
        problem.without_tasks().plan()
    assert e.value.field == "tasks"
    with pytest.raises(grasplan.InputError) as e:
        problem.without_placements().validate()
    assert e.value.field == "placement_sets"
    with pytest.raises(grasplan.InputError) as e:
        problem.with_task(problem.task_names[0], np.zeros((1, 6)))
    assert e.value.field == "name"
    with pytest.raises(grasplan.InputError) as e:
        grasplan.Problem.from_mesh(TEMPLATE, grasplan.Mesh(*read_obj(MESHES / "box_0.obj")), scale=0)
    assert e.value.field == "scale"


def test_a_urdf_hand_enters_the_problem():
    urdf = EXAMPLES / "hands" / "paper_hand.urdf"
    problem = grasplan.Problem.from_scene(BULB)
    from_urdf = problem.with_hand(urdf)
    assert from_urdf.fingers == problem.fingers
    # The URDF twin of the paper's hand plans the bulb to the same report (but its source).
    a = without_timing(json.loads(problem.plan(threads=2).report_json()))
    b = without_timing(json.loads(from_urdf.plan(threads=2).report_json()))
    a.pop("scene_file", None), b.pop("scene_file", None)
    assert a == b


def test_progress_reports_every_phase_to_its_end():
    calls = []
    grasplan.plan_scene(BULB, threads=2, progress=lambda *a: calls.append(a))
    phases = [c[0] for c in calls]
    assert set(phases) <= {"feasible", "optimum"} and phases[-1] == "optimum"
    assert calls[-1][1] == calls[-1][2]  # the last call: every task done
    for phase in set(phases):
        done = [d for p, d, _ in calls if p == phase]
        assert done == sorted(done)


def test_an_exception_in_progress_stops_the_plan_and_propagates():
    class Stop(Exception):
        pass

    def progress(phase, done, total):
        raise Stop(phase)

    with pytest.raises(Stop):
        grasplan.Problem.from_scene(BULB).plan(progress=progress)
    with pytest.raises(grasplan.InputError) as e:
        grasplan.plan_scene(BULB, progress=3)
    assert e.value.field == "progress"


def test_a_robot_hand_closes_to_first_contact_from_python():
    # The box with the Franka hand: first-contact closing, contacts on named links, and the
    # report's clearances, none inside the box by more than the contact tolerance.
    plan = grasplan.plan_scene(EXAMPLES / "box_franka.toml", threads=2)
    report = json.loads(plan.report_json())
    assert report["search"]["rejected"]["fingers_colliding"] == 0
    grasp = plan.grasps[0]
    for name, link in zip(grasp.contact_names, grasp.contact_links):
        assert (link is None) == (name == "palm")
    assert all(link.startswith("panda_") for link in grasp.contact_links if link)
    least = min(c["distance"] for g in report["grasps"] for c in g["clearances"])
    assert -1e-3 < least < 1e-3
