"""Mesh: triangle meshes from numpy arrays, validated by the library's mesh code."""

import numpy as np
import pytest

import grasplan


def box(a=1.5, b=2.0, c=0.5):
    """The box |x| ≤ a, |y| ≤ b, |z| ≤ c: 8 vertices, 12 triangles, outward."""
    v = np.array(
        [[x, y, z] for z in (-c, c) for y in (-b, b) for x in (-a, a)], dtype=np.float64
    )
    quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    f = np.array([t for q in quads for t in ([q[0], q[1], q[2]], [q[0], q[2], q[3]])])
    return v, f


def test_a_box_has_its_analytic_volume():
    v, f = box()
    m = grasplan.Mesh(v, f)
    assert m.is_closed
    assert m.volume == pytest.approx(8 * 1.5 * 2.0 * 0.5, rel=1e-14)
    assert m.vertices.shape == (8, 3) and m.faces.shape == (12, 3)
    assert m.notes["boundary_edges"] == 0 and m.notes["components"] == 1


def test_an_inward_box_is_turned_outward():
    v, f = box()
    m = grasplan.Mesh(v, f[:, ::-1].astype(np.int32))
    assert m.notes["reversed_inward"]
    assert m.volume == pytest.approx(12.0, rel=1e-14)


def test_a_box_is_one_convex_part():
    v, f = box()
    parts = grasplan.Mesh(v, f).convex_parts()
    assert len(parts) == 1
    assert sorted(map(tuple, parts[0])) == sorted(map(tuple, v))


def test_a_flat_sheet_has_no_convex_parts():
    m = grasplan.Mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 3]],
                      allow_open=True)
    assert m.notes["boundary_edges"] == 4
    with pytest.raises(grasplan.InputError, match="convex decomposition failed") as e:
        m.convex_parts()
    assert e.value.field == "faces"


def test_a_mesh_with_a_hole_raises_unless_allowed():
    v, f = box()
    with pytest.raises(grasplan.InputError, match="not closed: 3 boundary edges") as e:
        grasplan.Mesh(v, f[1:])
    assert e.value.field == "faces"
    m = grasplan.Mesh(v, f[1:], allow_open=True)
    assert not m.is_closed and m.volume is None


@pytest.mark.parametrize(
    "vertices, faces, field, message",
    [
        (np.zeros((8, 2)), None, "vertices", r"shape \(n, 3\), got \(8, 2\)"),
        (np.zeros(24), None, "vertices", r"shape \(n, 3\), got \(24,\)"),
        ("nan", None, "vertices", "row 3 has a non-finite value"),
        (None, "float", "faces", "integer vertex indices, got dtype"),
        (None, "8", "faces", "face 5 refers to vertex 8, but there are 8 vertices"),
        (None, "-1", "faces", "face 5 refers to vertex -1"),
        (None, np.zeros((0, 3), int), "faces", "empty"),
        (None, np.zeros((4, 4), int), "faces", r"shape \(n, 3\)"),
    ],
)
def test_bad_arrays_raise_input_error_naming_the_argument(vertices, faces, field, message):
    v, f = box()
    if isinstance(vertices, str):
        v[3, 1] = np.nan
    elif vertices is not None:
        v = vertices
    if isinstance(faces, str) and faces == "float":
        f = f.astype(float)
    elif isinstance(faces, str):
        f[5, 1] = int(faces)
    elif faces is not None:
        f = faces
    with pytest.raises(grasplan.InputError, match=message) as e:
        grasplan.Mesh(v, f)
    assert e.value.field == field


def test_a_trimesh_box_has_its_volume():
    trimesh = pytest.importorskip("trimesh")
    t = trimesh.creation.box(extents=[3.0, 4.0, 1.0])
    m = grasplan.Mesh.from_trimesh(t)
    assert m.volume == pytest.approx(12.0, rel=1e-14)
    assert m.volume == pytest.approx(t.volume, rel=1e-14)


def test_from_trimesh_needs_vertices_and_faces():
    with pytest.raises(grasplan.InputError, match="has no `vertices`") as e:
        grasplan.Mesh.from_trimesh(object())
    assert e.value.field == "mesh"
