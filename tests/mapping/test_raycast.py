"""Grid beams stop at the first occupied cell, like a LiDAR scan of the grid world."""

import numpy as np

from sos_mj.mapping.raycast import beams_facing, first_hits, sweep
from sos_mj.planning.grid import GridSpec


def test_beams_hit_the_nearest_wall_cell_and_miss_beyond_range():
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(40, 40))
    occupied = np.zeros(spec.shape, bool)
    occupied[:, 30] = True  # wall at x in [3.0, 3.1)
    occupied[:, 35] = True  # a second wall behind it, never seen
    hits = first_hits(
        occupied, spec, np.array([[1.0, 2.0], [1.0, 1.0]]), np.array([0.0, np.pi]), 2.5
    )
    assert hits.shape == (2, 2)  # the beams east hit; the beams west find nothing
    assert np.all((hits[:, 0] >= 3.0) & (hits[:, 0] < 3.0 + 0.1 / 4 + 1e-9))
    assert first_hits(occupied, spec, np.array([[1.0, 2.0]]), np.array([0.0]), 1.5).shape == (0, 2)


def test_hit_points_lie_in_occupied_cells_and_nothing_occupied_lies_before_them():
    rng = np.random.default_rng(0)
    spec = GridSpec(origin=(-2.0, -2.0), res=0.1, shape=(40, 40))
    occupied = rng.random(spec.shape) < 0.05
    origins = rng.uniform(-1.5, 1.5, (8, 2))
    angles = rng.uniform(-np.pi, np.pi, (8, 30))
    for o, a in zip(origins, angles, strict=True):
        for point in first_hits(occupied, spec, o[None], a[None], 2.0):
            cell = spec.world_to_cell(point)
            assert occupied[tuple(cell)]
            d = np.linalg.norm(point - o)
            before = o + np.outer(np.arange(0.025, d - 1e-9, 0.025), (point - o) / d)
            cells = spec.world_to_cell(before)
            cells = cells[spec.in_bounds(cells)]
            assert not occupied[cells[:, 0], cells[:, 1]].any()


def _cells_hit(occupied, spec, origins, angles, max_range):
    hits = first_hits(occupied, spec, origins, angles, max_range)
    return {tuple(c) for c in spec.world_to_cell(hits)} if len(hits) else set()


def test_beams_facing_unseen_cells_find_every_unseen_cell_a_full_scan_finds():
    """Fast path against the slow reference: cast only the beams facing unseen cells."""
    rng = np.random.default_rng(3)
    spec = GridSpec(origin=(-3.0, -3.0), res=0.1, shape=(60, 60))
    for trial in range(10):
        occupied = rng.random(spec.shape) < 0.03
        occupied[:, 45 + trial] = True
        unseen = occupied & (rng.random(spec.shape) < 0.5)
        origins = rng.uniform(-2.5, 2.5, (16, 2))
        beams = 90
        angles = rng.uniform(-np.pi, np.pi, (16, 1)) + 2 * np.pi * np.arange(beams) / beams
        full = _cells_hit(occupied, spec, origins, angles, 2.0)
        targets = spec.cell_to_world(np.argwhere(unseen))
        sensor, beam = beams_facing(origins, angles, targets, spec.res / np.sqrt(2), 2.0 + spec.res)
        assert len(sensor) < 16 * beams  # it does skip beams
        fast = _cells_hit(occupied, spec, origins[sensor], angles[sensor, beam][:, None], 2.0)
        unseen_set = {tuple(c) for c in np.argwhere(unseen)}
        assert full & unseen_set == fast & unseen_set
        assert fast <= full


def test_a_sensor_inside_a_target_disc_casts_every_beam():
    angles = np.linspace(0, 2 * np.pi, 8, endpoint=False)[None]
    sensor, beam = beams_facing(np.zeros((1, 2)), angles, np.array([[0.05, 0.0]]), 0.1, 2.0)
    assert beam.tolist() == list(range(8)) and set(sensor.tolist()) == {0}


def test_compiled_beams_facing_picks_the_reference_pairs_exactly():
    """The compiled pass over (sensor, target) pairs against the k-d tree reference, with
    sensors inside target discs, targets beyond reach, and none at all."""
    from sos_mj.mapping.raycast import beams_facing_reference

    rng = np.random.default_rng(5)
    for trial in range(30):
        n, b = int(rng.integers(1, 40)), int(rng.choice([8, 90, 360]))
        origins = rng.uniform(-3.0, 3.0, (n, 2))
        angles = rng.uniform(-4.0, 4.0, (n, 1)) + 2 * np.pi * np.arange(b) / b
        targets = rng.uniform(-5.0, 5.0, (int(rng.integers(0, 300)), 2))
        if trial % 3 == 0 and len(targets):
            targets[: min(len(targets), n)] = origins[: len(targets)] + 0.01  # inside a disc
        args = (origins, angles, targets, 0.07, 2.0 + 0.1 * trial % 1.0)
        fast, slow = beams_facing(*args), beams_facing_reference(*args)
        for f, s in zip(fast, slow, strict=True):
            np.testing.assert_array_equal(f, s)


def test_compiled_first_hits_are_the_reference_points_exactly():
    """The early-stopping march returns the reference's points, in its order."""
    from sos_mj.mapping.raycast import first_hits_reference

    spec = GridSpec(origin=(-4.0, -2.5), res=0.1, shape=(50, 80))
    rng = np.random.default_rng(11)
    for density in (0.0, 0.01, 0.05, 0.3):
        occupied = rng.random(spec.shape) < density
        origins = rng.uniform(-5.0, 5.0, size=(16, 2))  # some off the grid
        angles = rng.uniform(-np.pi, np.pi, size=(16, 45))
        fast = first_hits(occupied, spec, origins, angles, 2.0)
        reference = first_hits_reference(occupied, spec, origins, angles, 2.0)
        np.testing.assert_array_equal(fast, reference)


def test_a_sweep_finds_the_first_hits_and_sees_the_cells_up_to_them():
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(40, 40))
    occupied = np.zeros(spec.shape, bool)
    occupied[:, 30] = True  # a wall at x = 3.0 .. 3.1
    origins = np.array([[1.05, 2.05], [2.05, 1.05]])
    angles = np.linspace(-np.pi, np.pi, 72, endpoint=False)
    hits, seen = sweep(occupied, spec, origins, angles, 2.0)
    np.testing.assert_array_equal(hits, first_hits(occupied, spec, origins, angles, 2.0))
    assert seen[20, 10:31].all()  # along +x from the first sensor, up to the wall
    assert not seen[20, 31:].any()  # nothing behind the wall
    assert seen[10, 20:31].all() and not seen[10, 31:].any()
