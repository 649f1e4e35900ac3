"""ParticleState hands out kept views (state[name]); they must follow every change of the row
counts and of the arrays themselves."""

import numpy as np

from sph_mpi.fields import ParticleState


def _state(n=10):
    st = ParticleState(2, ["id", "x", "rho"], ["id", "x", "rho"])
    st.set_owned({"id": np.arange(n), "x": np.zeros((n, 2)), "rho": np.full(n, 1000.0)})
    return st


def test_views_follow_the_ghost_count_and_the_owned_rows():
    st = _state()
    assert st["rho"].shape == (10,) and st["x"].shape == (10, 2)
    st.set_ghost_count(4)
    assert st["rho"].shape == (14,) and st["x"].shape == (14, 2)
    st["rho"][10:] = 7.0  # a view: writes land in the state
    assert np.all(st["rho"][10:] == 7.0)
    st.set_ghost_count(0)
    assert st["rho"].shape == (10,)
    st.set_owned({"id": np.arange(3), "x": np.ones((3, 2)), "rho": np.full(3, 2.0)})
    assert st["rho"].shape == (3,) and np.all(st["rho"] == 2.0) and np.all(st["x"] == 1.0)


def test_views_follow_a_grown_array():
    st = _state()
    before = st["x"]
    st.set_ghost_count(1000)  # beyond the capacity: every array is reallocated
    after = st["x"]
    assert after.shape == (1010, 2) and not np.shares_memory(before, after)
    after[:10] = 3.0
    assert np.all(st.owned("x") == 3.0)


def test_a_float32_state_keeps_its_positions_in_float64():
    """precision float32: every real field single, the positions (now, at t = 0, at the last search)
    double, integers as registered; a row takes fewer bytes; the rows given are rounded once."""
    import pytest

    from sph_mpi.fields import row_bytes

    names = ["id", "kind", "x", "x0", "x_searched", "v", "rho", "p", "a", "drho"]
    single = ParticleState(2, names, names, "float32")
    assert {n: single[n].dtype.str for n in names} == {
        "id": "<i8", "kind": "|i1", "x": "<f8", "x0": "<f8", "x_searched": "<f8",
        "v": "<f4", "rho": "<f4", "p": "<f4", "a": "<f4", "drho": "<f4"}
    assert single.row_bytes() == row_bytes(2, names, "float32") == row_bytes(2, names) - 4 * (2 + 1 + 1 + 2 + 1)
    rho = np.full(3, 1000.0 + 1e-5)
    single.set_owned({n: (rho if n == "rho" else np.zeros((3, 2) if n in ("x", "x0", "x_searched", "v", "a")
                                                           else 3)) for n in names})
    assert np.all(single["rho"] == np.float32(1000.0 + 1e-5))  # rounded to the nearest float32
    with pytest.raises(ValueError, match="precision"):
        ParticleState(2, names, names, "float16")
