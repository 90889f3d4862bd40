"""Seeded random input: every call either answers or raises InputError, never anything
else (no panic, no crash, no other exception)."""

import numpy as np
import pytest

import grasplan

CASES = 300


def _maybe_bad(rng, a):
    """`a` (half the time), or `a` with a NaN, an infinity, a huge value, a wrong dtype or
    shape."""
    r = rng.integers(12)
    a = np.array(a, dtype=float)
    if r == 0 and a.size:
        a.flat[rng.integers(a.size)] = np.nan
    elif r == 1 and a.size:
        a.flat[rng.integers(a.size)] = -np.inf
    elif r == 2 and a.size:
        a.flat[rng.integers(a.size)] = 1e12
    elif r == 3:
        return a.astype(bool)
    elif r == 4:
        return a.reshape(-1)
    return a


@pytest.mark.parametrize("seed", range(3))
def test_random_meshes_answer_or_raise_input_error(seed):
    rng = np.random.default_rng(seed)
    answered = 0
    for _ in range(CASES):
        nv, nf = rng.integers(0, 9), rng.integers(0, 13)
        v = _maybe_bad(rng, rng.integers(-2, 3, size=(nv, 3)) * 0.5)
        f = rng.integers(0, max(nv, 1), size=(nf, 3))
        if nf and rng.integers(5) == 0:
            f[rng.integers(nf), rng.integers(3)] = rng.choice([-1, nv, nv + 5])
        try:
            m = grasplan.Mesh(v, f, allow_open=bool(rng.integers(2)))
        except grasplan.InputError as e:
            assert e.field in ("vertices", "faces")
            continue
        answered += 1
        assert m.is_closed == (m.volume is not None)
        assert m.faces.max() < len(m.vertices)
    assert answered > 0


@pytest.mark.parametrize("seed", range(3))
def test_random_contacts_answer_or_raise_input_error(seed):
    rng = np.random.default_rng(100 + seed)
    answered = 0
    for _ in range(CASES):
        n, k = rng.integers(0, 5), rng.integers(0, 6)
        n, k = (max(n, 1), max(k, 1)) if rng.integers(4) else (n, k)
        p = _maybe_bad(rng, rng.normal(size=(n, 3)))
        nr = rng.normal(size=(n, 3))
        if rng.integers(4):
            nr /= np.linalg.norm(nr, axis=1, keepdims=True)
        w = _maybe_bad(rng, rng.normal(size=(k, 6)))
        model = ["linearized", "exact", "frictionless", "soft_finger", "bad"][rng.integers(5)]
        mu, f_max = rng.uniform(-0.1, 1), rng.uniform(-1, 10)
        if rng.integers(2):
            model, mu, f_max = model.replace("bad", "exact"), abs(mu), abs(f_max) + 0.1
        kw = dict(mu=float(mu), f_max=float(f_max), model=model)
        if rng.integers(3) == 0:
            kw["edges"] = int(rng.integers(0, 12))
        try:
            q = grasplan.evaluate_contacts(p, nr, w, **kw)
        except grasplan.InputError as e:
            assert e.field in (
                "positions", "normals", "wrenches", "mu", "f_max", "model", "edges"
            ), e
            continue
        answered += 1
        assert q.sigmas.shape == (len(w),)
        assert q.holds == (q.q is not None) == (q.first_failing_index is None)
        if q.holds:
            assert q.q == np.max(q.sigmas)
        else:
            assert np.isnan(q.sigmas[q.first_failing_index])
    assert answered > 0
