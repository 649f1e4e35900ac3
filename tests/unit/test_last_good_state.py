"""The watchdog's copy of the last good state."""

import numpy as np

from sph_mpi.watchdog import LastGoodState


def test_last_good_state_copies_into_its_own_arrays():
    b = LastGoodState()
    assert not b.held
    x = np.arange(20.0).reshape(10, 2)
    b.take(0.5, 3, 1e-3, {"x": x, "id": np.arange(10)})
    x[:] = -1.0  # the copy is a copy
    first = b._arrays["x"]
    assert b.held and (b.t, b.step, b.dt) == (0.5, 3, 1e-3)
    assert np.array_equal(b.rows()["x"], np.arange(20.0).reshape(10, 2))
    b.take(0.6, 4, 1e-3, {"x": np.ones((8, 2)), "id": np.arange(8)})
    assert b._arrays["x"] is first and b.rows()["x"].shape == (8, 2)  # fewer rows: no new array
    b.take(0.7, 5, 1e-3, {"x": np.full((12, 2), 2.0), "id": np.arange(12)})
    assert np.array_equal(b.rows()["x"], np.full((12, 2), 2.0)) and np.array_equal(b.rows()["id"], np.arange(12))
