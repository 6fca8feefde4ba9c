"""Facts about OccupancyMap: LiDAR traversal, camera votes and planner queries."""

from __future__ import annotations

import numpy as np
import pytest

from sos_mj.mapping.grid import (
    FREE,
    OCCUPIED,
    UNKNOWN,
    WALL_RUN,
    OccupancyMap,
    ScanModel,
    Terrain,
    spec_for_bounds,
)
from sos_mj.planning.grid import GridSpec

RES = 0.1


def _spec(half: float = 3.0) -> GridSpec:
    return spec_for_bounds((-half, half, -half, half), RES)


def _cells(mask: np.ndarray) -> set[tuple[int, int]]:
    return {tuple(c) for c in np.argwhere(mask)}


def _chord(spec: GridSpec, p: np.ndarray, d: np.ndarray, length: float, cell) -> float:
    """Length (m) of the segment p + t d, 0 <= t < length, inside a cell (slab clipping)."""
    lo = np.asarray(spec.origin) + np.asarray(cell)[::-1] * spec.res
    t0, t1 = 0.0, length
    for a in (0, 1):
        if d[a] == 0.0:
            if not lo[a] <= p[a] < lo[a] + spec.res:
                return 0.0
            continue
        ta, tb = sorted(((lo[a] - p[a]) / d[a], (lo[a] + spec.res - p[a]) / d[a]))
        t0, t1 = max(t0, ta), min(t1, tb)
    return max(t1 - t0, 0.0)


@pytest.mark.parametrize(
    ("origin", "angle", "wall_x"),
    [
        ((0.37, 0.41), 0.3, 1.23),
        ((-0.52, 0.08), -0.7, 1.5),  # wall on a grid line
        ((0.05, -0.95), 1.2, 0.87),
        ((1.21, 0.33), 2.6, -1.94),
        ((0.0, 0.0), 0.0, 2.0),  # beam along a grid line, wall on a grid line
    ],
)
def test_single_beam_marks_crossed_cells_free_and_hit_cell_occupied(origin, angle, wall_x):
    spec = _spec()
    p = np.array(origin)
    d = np.array([np.cos(angle), np.sin(angle)])
    r = (wall_x - p[0]) / d[0]
    m = OccupancyMap(spec)
    m.integrate_scan(p, np.array([angle]), np.array([r]), np.array([True]), max_range=5.0)

    # Slow reference: step along the beam at res / 100.
    t = np.arange(0.0, r, RES / 100)
    ref = {tuple(c) for c in spec.world_to_cell(p + t[:, None] * d)}
    # The hit lies on the wall's surface; its cell is the one behind the surface.
    hit = tuple(spec.world_to_cell(np.array([wall_x + 1e-9 * np.sign(d[0]), p[1] + r * d[1]])))
    assert _cells(m.occupancy == OCCUPIED) == {hit}
    free = _cells(m.occupancy == FREE)
    assert hit not in free
    # Equal to the reference up to cells the beam clips by less than one reference step.
    for cell in free ^ (ref - {hit}):
        assert _chord(spec, p, d, r, cell) < RES / 100
    assert all(_chord(spec, p, d, r, c) > 0.0 for c in free)
    assert _cells(m.observed) == free | {hit}


def test_box_room_scan_finds_walls_and_nothing_outside():
    spec = _spec()
    xl, xh, yl, yh = -1.55, 1.45, -1.25, 1.35
    centre = np.array([(xl + xh) / 2, (yl + yh) / 2])
    angles = np.linspace(-np.pi, np.pi, 360, endpoint=False)
    d = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    with np.errstate(divide="ignore"):
        tx = np.where(d[:, 0] > 0, xh - centre[0], xl - centre[0]) / d[:, 0]
        ty = np.where(d[:, 1] > 0, yh - centre[1], yl - centre[1]) / d[:, 1]
    ranges = np.minimum(np.abs(tx), np.abs(ty))
    m = OccupancyMap(spec)
    m.integrate_scan(centre, angles, ranges, np.ones(360, bool), max_range=5.0)

    lo = spec.cell_to_world(np.argwhere(m.occupancy != UNKNOWN)) - RES / 2
    kinds = m.occupancy[m.occupancy != UNKNOWN]
    inside = (lo[:, 0] >= xl) & (lo[:, 0] + RES <= xh) & (lo[:, 1] >= yl) & (lo[:, 1] + RES <= yh)
    overlaps = (lo[:, 0] < xh) & (lo[:, 0] + RES > xl) & (lo[:, 1] < yh) & (lo[:, 1] + RES > yl)
    # Occupied cells touch a wall surface: they are not wholly inside the room ...
    assert not inside[kinds == OCCUPIED].any()
    # ... and lie within one cell of it.
    occ_c = lo[kinds == OCCUPIED] + RES / 2
    gap = np.maximum(
        np.maximum(xl - occ_c[:, 0], occ_c[:, 0] - xh),
        np.maximum(yl - occ_c[:, 1], occ_c[:, 1] - yh),
    )
    assert (gap <= RES).all()
    assert overlaps[kinds == FREE].all()
    # Every wall was hit.
    occ_lo = lo[kinds == OCCUPIED]
    assert (occ_lo[:, 0] < xl).any() and (occ_lo[:, 0] + RES > xh).any()
    assert (occ_lo[:, 1] < yl).any() and (occ_lo[:, 1] + RES > yh).any()


def test_no_hit_beams_clear_to_max_range_and_mark_nothing_occupied():
    spec = _spec()
    p = np.array([0.05, 0.13])
    angles = np.linspace(0, 2 * np.pi, 90, endpoint=False)
    max_range = 1.2
    # Hits beyond max_range count as no hit too.
    ranges = np.where(np.arange(90) % 2 == 0, np.inf, 2.0)
    hit = np.arange(90) % 2 == 1
    m = OccupancyMap(spec)
    new = m.integrate_scan(p, angles, ranges, hit, max_range)

    assert new.shape == (0, 2)
    assert not (m.occupancy == OCCUPIED).any()
    d = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    just_short = spec.world_to_cell(p + (max_range - 1e-3) * d)
    assert (m.occupancy[just_short[:, 0], just_short[:, 1]] == FREE).all()
    centres = spec.cell_to_world(np.argwhere(m.occupancy == FREE))
    assert (np.linalg.norm(centres - p, axis=1) <= max_range + RES / np.sqrt(2)).all()


def test_scan_never_frees_a_cell_it_hits():
    spec = _spec()
    p = np.array([0.05, 0.05])
    # The second beam runs just beside the first and passes through its hit cell.
    angles = np.array([0.0, 0.02])
    m = OccupancyMap(spec)
    m.integrate_scan(p, angles, np.array([1.0, 2.0]), np.array([True, True]), 5.0)
    hit_cell = tuple(spec.world_to_cell(p + [1.0 + 1e-6, 0.0]))
    assert m.occupancy[hit_cell] == OCCUPIED


def test_walls_survive_clear_scans_until_counter_runs_out():
    spec = _spec()
    model = ScanModel()
    p = np.array([0.05, 0.05])
    a, far = np.array([0.0]), np.array([np.inf])
    m = OccupancyMap(spec, model)
    new = m.integrate_scan(p, a, np.array([1.0]), np.array([True]), 3.0)
    wall = tuple(new[0])
    assert m.occupancy[wall] == OCCUPIED
    clear_scans = model.hit_gain // model.miss_loss
    for _ in range(clear_scans - 1):
        m.integrate_scan(p, a, far, np.array([False]), 3.0)
        assert m.occupancy[wall] == OCCUPIED
    m.integrate_scan(p, a, far, np.array([False]), 3.0)
    assert m.occupancy[wall] == FREE
    # Free ground that is hit again turns occupied on the first hit.
    for _ in range(5):
        m.integrate_scan(p, a, far, np.array([False]), 3.0)
    new = m.integrate_scan(p, a, np.array([1.0]), np.array([True]), 3.0)
    assert m.occupancy[wall] == OCCUPIED and [tuple(c) for c in new] == [wall]


@pytest.mark.parametrize("radius", [0.0, 0.1, 0.15, 0.25, 0.37])
def test_inflation_covers_exactly_cells_within_radius(radius):
    spec = GridSpec(origin=(0.0, 0.0), res=RES, shape=(25, 30))
    rng = np.random.default_rng(7)
    occupied = np.argwhere(rng.random(spec.shape) < 0.03)
    m = OccupancyMap(spec)
    m.integrate_classes(occupied, np.full(len(occupied), Terrain.OBSTACLE))

    all_cells = np.argwhere(np.ones(spec.shape, bool))
    c_all, c_occ = spec.cell_to_world(all_cells), spec.cell_to_world(occupied)
    dist = np.linalg.norm(c_all[:, None] - c_occ[None], axis=-1).min(axis=1)
    expected = (dist <= radius + 1e-9).reshape(spec.shape)
    np.testing.assert_array_equal(m.obstacle_mask(inflate=radius), expected)


@pytest.mark.parametrize("radius", [0.0, 0.15, 0.25, 0.37])
def test_a_mask_grown_cell_by_cell_is_the_mask_made_afresh(radius):
    """The remembered mask grown by new cells' discs alone (obstacles the sensors add a
    few at a time) equals the whole-grid transform at every step, and after a removal."""
    spec = GridSpec(origin=(0.0, 0.0), res=RES, shape=(40, 60))
    rng = np.random.default_rng(3)
    grown = OccupancyMap(spec)
    for step in range(12):
        if step == 8:  # a cell cleared: the mask is made again
            grown.occupancy[tuple(np.argwhere(grown.occupancy == OCCUPIED)[0])] = FREE
        cells = np.argwhere(rng.random(spec.shape) < 0.004)
        grown.occupancy[tuple(cells.T)] = OCCUPIED
        grown.water[tuple(cells[::2].T)] = True
        fresh = OccupancyMap(spec)
        fresh.occupancy[:], fresh.water[:] = grown.occupancy, grown.water
        np.testing.assert_array_equal(grown.obstacle_mask(radius), fresh.obstacle_mask(radius))
        np.testing.assert_array_equal(grown.hazard_mask(radius), fresh.hazard_mask(radius))


@pytest.mark.parametrize("radius", [0.0, 0.1, 0.25, 0.37])
def test_a_mask_mended_round_cleared_cells_is_the_mask_made_afresh(radius):
    """Cells cleared as well as added at each step (the UGV's LiDAR clears a noisy hit
    as it maps others), near each other, scattered, and on the grid's edge: the mask
    worked out again round the changed cells equals the whole-grid transform."""
    spec = GridSpec(origin=(0.0, 0.0), res=RES, shape=(40, 60))
    rng = np.random.default_rng(5)
    mended = OccupancyMap(spec)
    mended.occupancy[rng.random(spec.shape) < 0.05] = OCCUPIED
    mended.obstacle_mask(radius)
    for step in range(40):
        occupied = np.argwhere(mended.occupancy == OCCUPIED)
        if step % 3 == 0:  # scattered: a cleared cell anywhere, another added anywhere
            gone = occupied[rng.choice(len(occupied), 2, replace=False)]
        else:  # local: cells round one spot (a scan's reach), some on the edge
            centre = occupied[rng.integers(len(occupied))]
            gone = occupied[np.abs(occupied - centre).max(axis=1) <= 4]
        mended.occupancy[tuple(gone.T)] = FREE
        fresh_cells = np.clip(gone[:1] + rng.integers(-3, 4, size=(3, 2)), 0, [39, 59])
        mended.occupancy[tuple(fresh_cells.T)] = OCCUPIED
        fresh = OccupancyMap(spec)
        fresh.occupancy[:] = mended.occupancy
        np.testing.assert_array_equal(mended.obstacle_mask(radius), fresh.obstacle_mask(radius))


def test_cost_map_is_inverse_ct_on_mud_and_inf_on_water_and_obstacles():
    spec = GridSpec(origin=(0.0, 0.0), res=RES, shape=(5, 9))
    m = OccupancyMap(spec)
    cells = np.array([[2, 1], [2, 3], [2, 5], [2, 7]])
    classes = [Terrain.FREE, Terrain.MUD, Terrain.WATER, Terrain.OBSTACLE]
    m.integrate_classes(cells, classes, ct=[1.0, 0.4, 1.0, 1.0])

    cost = m.cost_map(unknown_cost=1.5)
    assert cost[2, 1] == 1.0
    assert cost[2, 3] == pytest.approx(1 / 0.4)
    assert cost[2, 5] == np.inf and cost[2, 7] == np.inf
    assert cost[0, 0] == 1.5
    assert m.cost_map(water_impassable=False)[2, 5] == 1.0
    inflated = m.cost_map(inflate=RES, water_inflate=RES)
    assert inflated[2, 6] == np.inf and inflated[1, 7] == np.inf and inflated[1, 5] == np.inf
    assert inflated[1, 6] == 1.0  # diagonal neighbours are sqrt(2) res away
    assert m.hazard_mask().sum() == 1 and m.hazard_mask()[2, 5]


def test_camera_samples_take_majority_vote_per_cell():
    spec = GridSpec(origin=(0.0, 0.0), res=RES, shape=(4, 4))
    m = OccupancyMap(spec)
    xy = np.array([[0.11, 0.12], [0.15, 0.18], [0.19, 0.11], [0.25, 0.05], [0.21, 0.02]])
    classes = [Terrain.MUD, Terrain.MUD, Terrain.FREE, Terrain.WATER, Terrain.FREE]
    m.integrate_classes(xy, classes, ct=[0.4, 0.6, 1.0, 1.0, 1.0])

    terrain = m.terrain()
    assert terrain[1, 1] == Terrain.MUD and m.ct[1, 1] == pytest.approx(0.5)
    assert terrain[0, 2] == Terrain.WATER  # a tie goes to the more dangerous class
    assert m.occupancy[0, 2] == FREE  # water is not an obstacle to the LiDAR
    assert _cells(m.observed) == {(1, 1), (0, 2)}
    # A later look that sees floor replaces the mud and its C_t.
    m.integrate_classes(np.array([[1, 1]]), [Terrain.FREE])
    assert m.terrain()[1, 1] == Terrain.FREE and m.ct[1, 1] == 1.0
    # Samples off the grid are ignored.
    m.integrate_classes(np.array([[-1.0, 0.05], [0.05, 9.0]]), [Terrain.OBSTACLE] * 2)
    assert not (m.occupancy == OCCUPIED).any()


def test_frontier_cells_are_free_and_touch_unknown():
    spec = _spec(2.0)
    m = OccupancyMap(spec)
    angles = np.linspace(-np.pi, np.pi, 120, endpoint=False)
    ranges = np.where(np.cos(angles) > 0.5, 0.8, np.inf)
    m.integrate_scan(np.array([0.03, -0.02]), angles, ranges, np.isfinite(ranges), 1.5)

    frontier = {tuple(c) for c in m.frontier_cells()}
    occ = np.pad(m.occupancy, 1, constant_values=FREE)  # off-grid is not unknown
    expected = set()
    for iy, ix in np.argwhere(m.occupancy == FREE):
        nbrs = occ[[iy, iy + 2, iy + 1, iy + 1], [ix + 1, ix + 1, ix, ix + 2]]
        if (nbrs == UNKNOWN).any():
            expected.add((iy, ix))
    assert frontier == expected and len(frontier) > 0


def test_known_fraction_counts_observed_cells():
    spec = GridSpec(origin=(0.0, 0.0), res=RES, shape=(10, 10))
    m = OccupancyMap(spec)
    assert m.known_fraction() == 0.0
    m.integrate_classes(np.argwhere(np.ones((5, 10), bool)), np.zeros(50, int))
    assert m.known_fraction() == 0.5


def test_spec_for_bounds_snaps_outward_to_the_lattice():
    spec = spec_for_bounds((-1.03, 2.0, 0.25, 1.0), 0.1)
    assert spec.origin == pytest.approx((-1.1, 0.2))
    assert spec.shape == (8, 31)
    assert spec_for_bounds((0.0, 0.3, 0.0, 0.7), 0.1).shape == (7, 3)  # 0.3 / 0.1 rounds off


def test_terrain_reach_charges_each_cell_the_worst_ct_within_reach():
    """A route along a mud edge pays for the mud under its outer wheel."""
    spec = GridSpec(origin=(0.0, 0.0), res=RES, shape=(9, 9))
    m = OccupancyMap(spec)
    every = np.argwhere(np.ones(spec.shape, bool))
    m.integrate_classes(every, [Terrain.FREE] * len(every))
    m.integrate_classes(np.array([[4, 4]]), [Terrain.MUD], ct=[0.5])
    plain = m.cost_map()
    assert plain[4, 5] == 1.0 and plain[4, 4] == 2.0
    reach = m.cost_map(terrain_reach=2 * RES)
    near = np.hypot(*(np.argwhere(reach == 2.0) - [4, 4]).T)
    assert near.max() <= 2 + 1e-9 and (reach == 2.0).sum() == 13  # the cells of a radius-2 disc
    assert reach[4, 7] == 1.0 and reach[2, 2] == 1.0  # 3 and 2√2 cells away
    assert np.array_equal(m.cost_map(terrain_reach=0.05), plain)  # under a cell: no reach


def test_unknown_cells_next_to_mapped_mud_cost_that_mud_and_known_ground_its_own():
    """Mud goes on past its mapped edge: the unknown beside it is priced as that mud."""
    spec = GridSpec(origin=(0.0, 0.0), res=RES, shape=(9, 12))
    m = OccupancyMap(spec)
    known = np.argwhere(np.ones((9, 6), bool))  # columns 0-5 mapped, 6-11 unknown
    m.integrate_classes(known, [Terrain.FREE] * len(known))
    m.integrate_classes(np.array([[4, 5]]), [Terrain.MUD], ct=[0.4])
    reach = 3 * RES
    cost = m.cost_map(unknown_cost=1.0, unknown_terrain_reach=reach)
    assert cost[4, 8] == pytest.approx(1 / 0.4)  # unknown, 3 cells from the mud
    assert cost[4, 9] == 1.0 and cost[0, 11] == 1.0  # unknown, farther off
    assert cost[4, 4] == 1.0  # known floor keeps its own cost (no terrain_reach here)
    assert cost[4, 5] == pytest.approx(1 / 0.4)
    assert m.cost_map(unknown_cost=3.0, unknown_terrain_reach=reach)[4, 7] == 3.0  # never cheaper
    assert np.array_equal(m.cost_map(unknown_cost=1.0), m.cost_map(unknown_terrain_reach=None))
    assert m.cost_map()[4, 8] == 1.0  # without the reach the unknown is plain floor


def _wall_into_the_unknown(length: int) -> OccupancyMap:
    """9 × 12 cells, columns 0-5 mapped floor and 6-11 unknown; a wall along row 4 over
    the ``length`` cells up to column 5, where the mapped ground ends."""
    m = OccupancyMap(GridSpec(origin=(0.0, 0.0), res=RES, shape=(9, 12)))
    known = np.argwhere(np.ones((9, 6), bool))
    m.integrate_classes(known, [Terrain.FREE] * len(known))
    wall = np.array([[4, ix] for ix in range(6 - length, 6)])
    m.integrate_classes(wall, [Terrain.OBSTACLE] * len(wall))
    return m


def test_a_wall_is_carried_on_into_the_unknown_along_its_line_only():
    """A wall mapped to the edge of the seen ground likely goes on the way it runs."""
    m = _wall_into_the_unknown(length=5)
    line = m.wall_continuations(reach=3 * RES)
    assert _cells(line) == {(4, 6), (4, 7), (4, 8)}
    beyond = np.zeros(m.spec.shape, bool)
    beyond[:, 8:] = True
    assert _cells(m.wall_continuations(reach=3 * RES, beyond=beyond)) == {(4, 6), (4, 7)}
    m.integrate_classes(np.array([[4, 7]]), [Terrain.FREE])  # seen free: the wall ends
    assert _cells(m.wall_continuations(reach=3 * RES)) == {(4, 6)}


def _block_before_seen_floor(floor_columns: int) -> OccupancyMap:
    """12 × 12 cells: a block over rows 6-11 and columns 0-5, its face along row 6; the
    floor in front of the face (rows 0-5) seen over columns 0 to ``floor_columns`` - 1,
    the rest unknown, as where the round edge of the camera's footprint cuts a block."""
    m = OccupancyMap(GridSpec(origin=(0.0, 0.0), res=RES, shape=(12, 12)))
    floor = np.argwhere(np.ones((6, floor_columns), bool))
    m.integrate_classes(floor, [Terrain.FREE] * len(floor))
    block = np.argwhere(np.ones((6, 6), bool)) + [6, 0]
    m.integrate_classes(block, [Terrain.OBSTACLE] * len(block))
    return m


def test_a_blocks_cross_section_is_carried_across_its_face_unless_faces_must_be_seen():
    """A block's columns cut by the footprint's edge are runs of wall cells too; only a run
    with floor seen beside each of its last cells is a face, and only a face goes on."""
    reach = 3 * RES
    cut = _block_before_seen_floor(floor_columns=4)
    in_front = {(iy, ix) for iy in range(6) for ix in (4, 5)}  # unseen ground before the face
    assert _cells(cut.wall_continuations(reach)) & in_front  # the columns carried south
    # no run has floor seen beside it to its end: nothing is carried on
    assert not cut.wall_continuations(reach, faces="seen").any()
    seen = _block_before_seen_floor(floor_columns=6)
    faces = _cells(seen.wall_continuations(reach, faces="seen"))
    assert {(6, 6), (6, 7), (6, 8)} <= faces  # the face row, its floor seen, goes on
    assert not {(9, 6), (11, 6)} & faces  # rows inside the block, no floor beside them
    # the same wall seen from its floor side is carried on either way
    wall = _wall_into_the_unknown(length=5)
    assert np.array_equal(
        wall.wall_continuations(reach, faces="seen"), wall.wall_continuations(reach)
    )


def _wall_met_at_its_end() -> OccupancyMap:
    """12 × 12 cells: a wall up column 5 over rows 0-7, its west face seen (floor over
    columns 0-4, rows 0-5); a second wall over rows 6-7, columns 0-4, meets it at its
    mapped end, as a pocket's side meets its back wall. Rows 8 on and the east unknown."""
    m = OccupancyMap(GridSpec(origin=(0.0, 0.0), res=RES, shape=(12, 12)))
    floor = np.argwhere(np.ones((6, 5), bool))
    m.integrate_classes(floor, [Terrain.FREE] * len(floor))
    walls = np.array([[iy, 5] for iy in range(8)] + [[iy, ix] for iy in (6, 7) for ix in range(5)])
    m.integrate_classes(walls, [Terrain.OBSTACLE] * len(walls))
    return m


def _bank_cut_diagonally() -> OccupancyMap:
    """16 × 16 cells: a bank over rows 8-15 mapped only where row + column ≤ 16 (the
    footprint's edge cutting it in a staircase), its face along row 8 with the floor in
    front seen over rows 0-7, columns 0-8; the rest unknown."""
    m = OccupancyMap(GridSpec(origin=(0.0, 0.0), res=RES, shape=(16, 16)))
    floor = np.argwhere(np.ones((8, 9), bool))
    m.integrate_classes(floor, [Terrain.FREE] * len(floor))
    bank = np.array([[iy, ix] for iy in range(8, 16) for ix in range(16) if iy + ix <= 16])
    m.integrate_classes(bank, [Terrain.OBSTACLE] * len(bank))
    return m


def test_a_wall_met_at_its_end_goes_on_with_junctions_and_a_staircase_does_not():
    """Where another wall meets a wall's mapped end, the junction's cells have no floor
    beside them: "seen" stops the wall there, "junctions" (floor beside one of the last
    cells of a run along an axis) carries it on. A staircase of mapped cells along the
    footprint's diagonal edge has floor beside its last cell alone, and neither carries
    it on across the ground in front of the bank's face."""
    reach = 3 * RES
    met = _wall_met_at_its_end()
    up = {(8, 5), (9, 5), (10, 5)}
    assert up <= _cells(met.wall_continuations(reach))
    assert not up & _cells(met.wall_continuations(reach, faces="seen"))
    assert up <= _cells(met.wall_continuations(reach, faces="junctions"))
    cut = _bank_cut_diagonally()
    in_front = {(iy, ix) for iy in range(8) for ix in range(9, 16)}  # unseen, before the face
    assert _cells(cut.wall_continuations(reach)) & in_front  # the staircase carried on
    for faces in ("seen", "junctions"):
        assert not _cells(cut.wall_continuations(reach, faces=faces)) & in_front, faces


def test_a_wall_seen_shorter_than_its_run_or_across_its_thickness_is_not_carried_on():
    short = _wall_into_the_unknown(length=round(WALL_RUN / RES))
    assert not short.wall_continuations(reach=1.0).any()
    thick = _wall_into_the_unknown(length=5)
    rows = np.array([[iy, 5] for iy in (3, 5)])  # three cells thick at its end
    thick.integrate_classes(rows, [Terrain.OBSTACLE] * 2)
    line = thick.wall_continuations(reach=3 * RES)
    assert _cells(line) == {(4, 6), (4, 7), (4, 8)}  # along its length only


def test_unknown_cells_by_a_wall_s_continuation_cost_at_least_the_wall_prior():
    m = _wall_into_the_unknown(length=5)
    prior = (3 * RES, 10.0)
    cost = m.cost_map(inflate=RES, unknown_cost=1.0, unknown_wall=prior)
    assert cost[4, 8] == 10.0 and cost[3, 7] == 10.0 and cost[4, 9] == 10.0
    assert cost[4, 10] == 1.0 and cost[2, 8] == 1.0  # past the reach, or beside the line
    assert cost[2, 6] == 1.0  # unknown beside the wall's end is not taken for wall
    assert cost[4, 3] == np.inf and cost[1, 3] == 1.0  # the wall, and known floor
    assert m.cost_map(inflate=RES, unknown_cost=20.0, unknown_wall=prior)[4, 8] == 20.0
    assert np.array_equal(m.cost_map(inflate=RES), m.cost_map(inflate=RES, unknown_wall=None))


def test_a_block_is_carried_on_along_its_rows_but_not_diagonally_from_its_corners():
    m = OccupancyMap(GridSpec(origin=(0.0, 0.0), res=RES, shape=(12, 12)))
    known = np.argwhere(np.ones((12, 6), bool))
    m.integrate_classes(known, [Terrain.FREE] * len(known))
    block = np.argwhere(np.pad(np.ones((5, 5), bool), ((4, 3), (1, 6))))  # rows 4-8, cols 1-5
    m.integrate_classes(block, [Terrain.OBSTACLE] * len(block))
    line = m.wall_continuations(reach=2 * RES)
    assert _cells(line) == {(iy, ix) for iy in range(4, 9) for ix in (6, 7)}
