"""Meshes from numpy arrays: dtypes, strides and shapes are taken or refused clearly, and a
large array is read once, not copied by numpy on the way in."""
import tracemalloc

import numpy as np
import pytest

import grasp_planner as gp
from conftest import without_timings


def box(size=(0.06, 0.04, 0.1)):
    """A closed box centred at the origin: 8 vertices, 12 outward triangles."""
    sx, sy, sz = (s / 2 for s in size)
    V = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
    F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    return V, F


def test_every_accepted_layout_gives_the_same_mesh():
    V, F = box()
    reference = gp.Mesh(V, F)
    assert reference.vertices.shape == (8, 3) and reference.faces.shape == (12, 3)
    assert reference.report()["watertight"]
    Vt = np.asfortranarray(V)
    strided = np.zeros((8, 6))
    strided[:, ::2] = V
    variants = [(Vt, F), (strided[:, ::2], F), (V, F.astype(np.int32)),
                (V, F.astype(np.uint16)), (V, np.asfortranarray(F)), (V.tolist(), F.tolist())]
    for Vv, Fv in variants:
        mesh = gp.Mesh(Vv, Fv)
        np.testing.assert_array_equal(mesh.vertices, reference.vertices)
        np.testing.assert_array_equal(mesh.faces, reference.faces)
    # float32 is widened exactly (the welded order is the mesh's own, hence the comparison
    # with the widened array's mesh)
    V32 = V.astype(np.float32)
    np.testing.assert_array_equal(gp.Mesh(V32, F).vertices, gp.Mesh(V32.astype(np.float64), F).vertices)


@pytest.mark.parametrize("V,F,error,text", [
    (np.zeros((4, 2)), np.zeros((1, 3), int), ValueError, "vertices: expected shape (n, 3), got (4, 2)"),
    (np.zeros(12), np.zeros((1, 3), int), ValueError, "vertices: expected shape (n, 3), got (12,)"),
    (np.zeros((4, 3), complex), np.zeros((1, 3), int), TypeError, "vertices: dtype complex128 is not supported"),
    (np.array([["a", "b", "c"]]), np.zeros((1, 3), int), TypeError, "vertices: dtype <U1 is not supported"),
    (np.zeros((4, 3)), np.zeros((1, 3)), TypeError, "faces: dtype float64 is not supported"),
    (np.zeros((4, 3)), np.zeros((1, 4), int), ValueError, "faces: expected shape (n, 3), got (1, 4)"),
    (np.zeros((4, 3)), np.array([[0, 1, -2]]), ValueError, "faces[0, 2] = -2"),
    (np.zeros((4, 3)), np.array([[0, 1, 2**40]]), ValueError, "faces[0, 2] = 1099511627776"),
    (np.zeros((4, 3)), np.array([[0, 1, 9]]), ValueError, "face 0 refers to vertex 9, but there are 4"),
    (np.array([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]]), np.array([[0, 1, 2]]), ValueError, "non-finite"),
    (np.array([[0, 0, 0], [1, 0, 0], [0, np.inf, 0]], np.float32), np.array([[0, 1, 2]]), ValueError, "non-finite"),
    (None, np.zeros((1, 3), int), TypeError, "vertices"),
])
def test_bad_arrays_are_refused_naming_the_array(V, F, error, text):
    with pytest.raises(error) as e:
        gp.Mesh(V, F)
    assert text in str(e.value)


def test_a_large_array_is_not_copied_by_numpy():
    # 2M vertices in float32, strided (every other row of a bigger array), and int64
    # faces: neither needs a converted numpy copy; the library reads them once.
    n = 2_000_000
    rng = np.random.default_rng(1)
    big = rng.random((2 * n, 3), dtype=np.float32)
    V = big[::2]
    F = np.arange(3 * (n - 2), dtype=np.int64).reshape(-1, 3) % n
    tracemalloc.start()
    try:
        gp.Mesh(V, F)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    # numpy traces its array allocations; a converted copy would be 24 MB or more.
    assert peak < 1_000_000, peak


def test_a_box_from_arrays_is_planned(tmp_path):
    V, F = box()
    plan = gp.plan(gp.Mesh(V, F, name="box"), gp.Hand(fingers=2, friction=0.5), top=3)
    assert plan.mesh["file"] == "box" and plan.status == "success", plan.message
    g = plan.best
    assert g.contact_positions.shape == (2, 3) and g.forces.shape == (2, 3)
    assert g.frictionless.hessian.shape == (6, 6) and g.frictional.eigenvalues.shape == (6,)
    # Every contact is on the box's surface: one coordinate at a face.
    half = np.array([0.03, 0.02, 0.05])
    assert np.all(np.min(np.abs(np.abs(g.contact_positions) - half), axis=1) < 1e-9)
    # and the forces balance (A2).
    np.testing.assert_allclose(g.forces.sum(axis=0), 0, atol=1e-9 * np.abs(g.forces).max())


def torus(R=0.04, r=0.015, n=64, m=32):
    """A torus about z (m): n x m vertices, outward-facing triangles."""
    u, v = np.meshgrid(np.arange(n) * 2 * np.pi / n, np.arange(m) * 2 * np.pi / m, indexing="ij")
    V = np.stack([(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], -1).reshape(-1, 3)
    F = []
    for i in range(n):
        for j in range(m):
            a, b, c, d = i * m + j, ((i + 1) % n) * m + j, ((i + 1) % n) * m + (j + 1) % m, i * m + (j + 1) % m
            F += [[a, b, c], [a, c, d]]
    return V, np.array(F)


def test_arrays_written_as_obj_with_17_digits_plan_as_the_arrays(tmp_path):
    # The OBJ reader reads doubles, correctly rounded: 17 significant digits give back every
    # coordinate bit for bit, so the file plans exactly as the arrays do (it read floats until
    # 2026-12-23: contacts then differed by about 1e-7 m).
    V, F = torus()
    path = tmp_path / "torus.obj"
    path.write_text("".join("v %.17g %.17g %.17g\n" % tuple(p) for p in V) +
                    "".join("f %d %d %d\n" % tuple(f + 1) for f in F))
    from_file, from_arrays = gp.load_mesh(str(path)), gp.Mesh(V, F, name="torus")
    # (both keep the vertices in the order the faces first use them)
    np.testing.assert_array_equal(np.asarray(from_file.vertices), np.asarray(from_arrays.vertices))
    hand = gp.Hand(fingers=3, friction=0.5)
    a = without_timings(gp.plan(from_arrays, hand, top=5).data)
    b = without_timings(gp.plan(from_file, hand, top=5).data)
    assert a["grasps"] and a["frictional_grasps"]
    for plan in (a, b):
        plan["mesh"].pop("file")
    assert a == b
