import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy import ndimage

from sos_mj.planning.astar import plan
from sos_mj.planning.grid import GridSpec
from sos_mj.planning.smoothing import (
    farthest_clear,
    path_cost_world,
    segment_cost,
    segment_costs,
    segment_costs_reference,
    segment_pieces,
    segments_clear,
    smooth_path,
    touched_cells,
)


def blob_map(rng: np.random.Generator, shape=(40, 60)) -> np.ndarray:
    """Obstacle and water blobs (grown seeds) and mud patches on free floor."""
    cost = np.ones(shape)
    mud = ndimage.binary_dilation(rng.random(shape) < 0.01, iterations=3)
    cost[mud] = 1.0 / 0.4
    blocked = ndimage.binary_dilation(rng.random(shape) < 0.008, iterations=3)
    cost[blocked] = np.inf
    return cost


def densely_sampled_cells(spec: GridSpec, polyline: np.ndarray) -> np.ndarray:
    """Cells under points every res/50 along the polyline (an independent check)."""
    samples = []
    for a, b in zip(polyline[:-1], polyline[1:], strict=True):
        n = int(np.ceil(np.linalg.norm(b - a) / (spec.res / 50))) + 1
        samples.append(a + np.linspace(0.0, 1.0, n)[:, None] * (b - a))
    return spec.world_to_cell(np.concatenate(samples))


def plan_on_blob_map(seed: int):
    rng = np.random.default_rng(seed)
    spec = GridSpec(origin=(-3.0, -2.0), res=0.1, shape=(40, 60))
    cost = blob_map(rng)
    free = np.argwhere(np.isfinite(cost))
    while True:
        start, goal = spec.cell_to_world(free[rng.choice(len(free), 2, replace=False)])
        path = plan(cost, spec, start, goal)
        if path is not None and len(path.cells) > 10:
            return cost, spec, path


@pytest.mark.parametrize("seed", range(5))
def test_smoothed_path_never_crosses_impassable_and_never_costs_more(seed):
    cost, spec, path = plan_on_blob_map(seed)
    smoothed = smooth_path(cost, spec, path.xy)
    cells = densely_sampled_cells(spec, smoothed)
    assert spec.in_bounds(cells).all()
    assert np.isfinite(cost[cells[:, 0], cells[:, 1]]).all()
    assert path_cost_world(cost, spec, smoothed) <= path.cost * (1 + 1e-9)
    assert len(smoothed) <= len(path.xy)
    np.testing.assert_array_equal(smoothed[[0, -1]], path.xy[[0, -1]])


@pytest.mark.parametrize("seed", range(3))
def test_astar_polyline_integrates_to_its_astar_cost(seed):
    cost, spec, path = plan_on_blob_map(seed)
    assert path_cost_world(cost, spec, path.xy) == pytest.approx(path.cost, rel=1e-12)


def test_empty_map_smooths_to_start_and_goal():
    spec = GridSpec(origin=(0.0, 0.0), res=0.2, shape=(30, 50))
    cost = np.ones(spec.shape)
    path = plan(cost, spec, np.array([0.3, 0.5]), np.array([9.1, 4.7]))
    smoothed = smooth_path(cost, spec, path.xy)
    np.testing.assert_array_equal(smoothed, path.xy[[0, -1]])
    # The straight line is shorter than the 8-connected staircase.
    assert path_cost_world(cost, spec, smoothed) < path.cost


def test_shortcut_through_costly_mud_is_refused():
    spec = GridSpec(origin=(0.0, 0.0), res=1.0, shape=(7, 7))
    cost = np.ones(spec.shape)
    cost[1:6, 1:6] = 10.0
    around = [(0, ix) for ix in range(7)] + [(iy, 6) for iy in range(1, 7)]
    path_xy = spec.cell_to_world(np.array(around))
    smoothed = smooth_path(cost, spec, path_xy)
    np.testing.assert_array_equal(smoothed, spec.cell_to_world(np.array([[0, 0], [0, 6], [6, 6]])))


def test_segment_between_diagonal_obstacles_is_blocked():
    spec = GridSpec(origin=(0.0, 0.0), res=1.0, shape=(2, 2))
    cost = np.ones(spec.shape)
    cost[0, 1] = cost[1, 0] = np.inf
    # The segment only grazes the blocked cells at the shared vertex (1, 1).
    assert segment_cost(cost, spec, np.array([0.5, 0.5]), np.array([1.5, 1.5])) == np.inf
    touched = {tuple(c) for c in touched_cells(spec, np.array([0.5, 0.5]), np.array([1.5, 1.5]))}
    assert touched == {(0, 0), (0, 1), (1, 0), (1, 1)}


def test_segment_integral_matches_dense_midpoint_rule():
    rng = np.random.default_rng(3)
    spec = GridSpec(origin=(1.0, -1.0), res=0.3, shape=(20, 20))
    cost = rng.uniform(1.0, 3.0, spec.shape)
    for _ in range(20):
        a, b = rng.uniform([1.0, -1.0], [7.0, 5.0], size=(2, 2))
        cells, lengths = segment_pieces(spec, a, b)
        assert lengths.sum() == pytest.approx(np.linalg.norm(b - a))
        n = 20000
        mids = a + ((np.arange(n) + 0.5) / n)[:, None] * (b - a)
        mc = spec.world_to_cell(mids)
        dense = cost[mc[:, 0], mc[:, 1]].mean() * np.linalg.norm(b - a)
        assert segment_cost(cost, spec, a, b) == pytest.approx(dense, rel=2e-3)


def test_path_leaving_the_grid_costs_inf():
    spec = GridSpec(origin=(0.0, 0.0), res=1.0, shape=(3, 3))
    cost = np.ones(spec.shape)
    assert path_cost_world(cost, spec, np.array([[0.5, 0.5], [4.5, 0.5]])) == np.inf
    assert path_cost_world(cost, spec, np.array([[0.5, 0.5]])) == 0.0


def test_batched_segment_costs_equal_one_at_a_time():
    # Segments of very different lengths share one padded batch.
    rng = np.random.default_rng(11)
    spec = GridSpec(origin=(0.0, 0.0), res=0.25, shape=(24, 32))
    cost = rng.uniform(1.0, 2.0, spec.shape)
    cost[rng.random(spec.shape) < 0.03] = np.inf
    starts = rng.uniform([0.0, 0.0], [8.0, 6.0], size=(40, 2))
    ends = starts + rng.normal(0.0, 2.0, size=(40, 2)) * rng.random((40, 1))
    ends[0] = starts[0]
    batched = segment_costs(cost, spec, starts, ends)
    single = [segment_cost(cost, spec, a, b) for a, b in zip(starts, ends, strict=True)]
    np.testing.assert_allclose(batched, single, rtol=1e-12)
    assert np.isinf(batched).any() and np.isfinite(batched).any()


FAST_SPEC = GridSpec(origin=(-1.0, -0.5), res=0.1, shape=(12, 20))
# world coordinates on and off the grid; two thirds of them on grid lines or cell centres,
# where segments run through vertices and along edges (the reference's hard cases)
coordinate = st.one_of(
    st.floats(-1.3, 1.3, allow_nan=False),
    st.integers(-13, 13).map(lambda k: k * 0.1),
    st.integers(-13, 12).map(lambda k: (k + 0.5) * 0.1),
)


@settings(max_examples=150, deadline=None, database=None)
@given(
    blocked=hnp.arrays(bool, FAST_SPEC.shape, elements=st.sampled_from([False] * 5 + [True])),
    ends=st.lists(st.tuples(*[coordinate] * 4), min_size=1, max_size=30),
)
def test_compiled_segments_clear_is_the_reference_exactly(blocked, ends):
    cost = np.where(blocked, np.inf, 1.0)
    seg = np.array(ends, dtype=float)
    a, b = seg[:, :2], seg[:, 2:]
    expected = np.isfinite(segment_costs_reference(cost, FAST_SPEC, a, b))
    np.testing.assert_array_equal(segments_clear(cost, FAST_SPEC, a, b), expected)


@settings(max_examples=150, deadline=None, database=None)
@given(
    blocked=hnp.arrays(bool, FAST_SPEC.shape, elements=st.sampled_from([False] * 5 + [True])),
    rows=st.lists(
        st.lists(st.tuples(coordinate, coordinate), min_size=2, max_size=8),
        min_size=1,
        max_size=6,
    ),
)
def test_the_farthest_point_in_sight_is_the_last_clear_segment_of_all(blocked, rows):
    """Searched from the far end, the index is the one found by testing every segment."""
    cost = np.where(blocked, np.inf, 1.0)
    k = min(len(r) for r in rows)
    points = np.array([r[:k] for r in rows], dtype=float)  # (n, K, 2), row i from points[i, 0]
    starts = points[:, 0] + 0.03
    clear = segments_clear(
        cost, FAST_SPEC, np.repeat(starts, k, axis=0), points.reshape(-1, 2)
    ).reshape(len(rows), k)
    clear[:, 0] = True
    expected = k - 1 - np.argmax(clear[:, ::-1], axis=1)
    np.testing.assert_array_equal(farthest_clear(cost, FAST_SPEC, starts, points), expected)


@settings(max_examples=150, deadline=None, database=None)
@given(
    cells=hnp.arrays(
        float, FAST_SPEC.shape, elements=st.sampled_from([1.0] * 6 + [1 / 0.45, 2.5, np.inf])
    ),
    ends=st.lists(st.tuples(*[coordinate] * 4), min_size=1, max_size=30),
)
def test_compiled_segment_costs_are_the_reference_bit_for_bit(cells, ends):
    # Bit for bit, not close: a last-digit difference can flip a shortcut's cost against
    # the path it replaces, and with it a mission (the same seed must give the same run).
    seg = np.array(ends, dtype=float)
    a, b = seg[:, :2], seg[:, 2:]
    fast, reference = (f(cells, FAST_SPEC, a, b) for f in (segment_costs, segment_costs_reference))
    np.testing.assert_array_equal(fast, reference)
    assert fast.tobytes() == reference.tobytes()


def test_compiled_segment_costs_are_the_reference_bit_for_bit_on_a_large_map():
    # Segments up to 100 m over a 60 x 40 m map at 0.1 m, in one batch of very different
    # lengths: hundreds of pieces per row, so numpy's pairwise sums run over many blocks.
    rng = np.random.default_rng(4)
    spec = GridSpec(origin=(-30.0, -20.0), res=0.1, shape=(400, 600))
    cost = np.where(rng.random(spec.shape) < 0.3, 1 / 0.45, 1.0)
    cost[rng.random(spec.shape) < 1e-5] = np.inf
    starts = rng.uniform([-31.0, -21.0], [31.0, 21.0], size=(128, 2))
    ends = rng.uniform([-31.0, -21.0], [31.0, 21.0], size=(128, 2)) * rng.random((128, 1))
    fast = segment_costs(cost, spec, starts, ends)
    assert fast.tobytes() == segment_costs_reference(cost, spec, starts, ends).tobytes()
    assert np.isinf(fast).any() and np.isfinite(fast).sum() > 32
