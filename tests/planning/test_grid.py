import numpy as np

from sos_mj.planning.grid import GridSpec


def test_cell_centre_follows_the_convention():
    spec = GridSpec(origin=(-2.0, 1.0), res=0.5, shape=(4, 6))
    # Centre of [iy, ix] = (x0 + (ix + 0.5) res, y0 + (iy + 0.5) res).
    np.testing.assert_allclose(spec.cell_to_world(np.array([3, 1])), [-1.25, 2.75])


def test_world_to_cell_inverts_cell_to_world_on_every_cell():
    spec = GridSpec(origin=(0.3, -0.7), res=0.1, shape=(7, 9))
    cells = np.stack(np.indices(spec.shape), axis=-1).reshape(-1, 2)
    np.testing.assert_array_equal(spec.world_to_cell(spec.cell_to_world(cells)), cells)


def test_in_bounds_and_bounds():
    spec = GridSpec(origin=(1.0, 2.0), res=0.5, shape=(2, 3))
    assert spec.bounds == (1.0, 2.5, 2.0, 3.0)
    cells = np.array([[0, 0], [1, 2], [2, 0], [0, 3], [-1, 0]])
    np.testing.assert_array_equal(spec.in_bounds(cells), [True, True, False, False, False])
    outside = spec.world_to_cell(np.array([0.9, 2.1]))
    assert not spec.in_bounds(outside)


def test_flat_index_is_numpys_row_major_order():
    spec = GridSpec(origin=(0.0, 0.0), res=0.5, shape=(3, 5))
    cells = np.argwhere(np.ones(spec.shape, dtype=bool))  # every cell, (15, 2)
    flat = spec.flat_index(cells)
    assert np.array_equal(flat, np.ravel_multi_index(cells.T, spec.shape))
    values = np.random.default_rng(0).random(spec.shape)
    assert np.array_equal(values.ravel()[flat], values[cells[:, 0], cells[:, 1]])
    assert spec.flat_index(np.array([2, 4])) == 14  # one cell, (2,) → scalar
