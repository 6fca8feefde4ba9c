"""MPPI (eq. 16–21) on MuJoCo rollouts keeps the UGV out of water that A* passes close to."""

import numpy as np
import pytest

from sos_mj.agents.ugv import UgvParams
from sos_mj.mapping.truth import grid_spec_for, rasterise
from sos_mj.mission.refinement import MppiRefiner
from sos_mj.planning import astar, mppi, smoothing
from sos_mj.scenario.load import load_scenario
from sos_mj.sim import paths, rosbot
from sos_mj.sim.particles import ParticleParams
from sos_mj.sim.world import World


def entered_water(trajectories, hazard_mask, spec) -> np.ndarray:
    """(N,) bool: which trajectories (N, T, 2) come within the UGV's half width of water."""
    cells = spec.world_to_cell(trajectories)
    inside = spec.in_bounds(cells)
    wet = np.zeros(cells.shape[:-1], dtype=bool)
    wet[inside] = hazard_mask[cells[inside][:, 0], cells[inside][:, 1]]
    return wet.any(axis=1)


@pytest.fixture(scope="module")
def near_the_pool():
    """fig9: the UGV 1.5 m before A*'s raw route first passes within 0.5 m of water."""
    scen = load_scenario(paths.SCENARIOS / "fig9_hazard_mud.xml")
    spec = grid_spec_for(scen.info)
    truth = rasterise(scen.info, spec)  # the UAV has mapped everything
    # raw A*: water impassable (eq. 3 on the robot's position), obstacles inflated
    cost = truth.cost_map(inflate=rosbot.RADIUS, water_inflate=0.0)
    path = astar.plan(cost, spec, np.array(scen.info.start[:2]), np.array(scen.info.goal))
    route = smoothing.smooth_path(cost, spec, path.xy)
    dense = np.concatenate(
        [np.linspace(a, b, 50) for a, b in zip(route[:-1], route[1:], strict=True)]
    )
    near = truth.hazard_mask(inflate=0.5)[tuple(spec.world_to_cell(dense).T)]
    first = int(np.argmax(near))
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    start = dense[np.searchsorted(along, along[first] - 1.5)]
    ahead = dense[np.searchsorted(along, along[first] - 1.0)]
    yaw = np.arctan2(*(ahead - start)[::-1])
    world = World(scen, with_uav=False)
    qpos, qvel = world.ugv_state()
    qpos[:2], qpos[3:7] = start, [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
    rest = route[np.linalg.norm(route - start, axis=1) > 0]
    keep = [i for i, p in enumerate(rest) if np.dot(p - start, ahead - start) > 0]
    waypoints = np.vstack([start, rest[keep]])
    return scen, spec, truth, (qpos, qvel, np.array([0.5, 0.0])), waypoints


def test_refined_waypoints_at_least_halve_the_share_of_rollouts_entering_water(near_the_pool):
    scen, spec, truth, state, raw = near_the_pool
    ugv = UgvParams(radius=rosbot.RADIUS)
    params = mppi.MPPIParams(n_samples=256, n_iter=3, sigma=0.15)
    refiner = MppiRefiner(
        scen.info, spec, params, ParticleParams(), ugv, 4.0, np.random.default_rng(1)
    )
    refined = refiner.refine(truth, state, raw, budget=None)
    judge = MppiRefiner(
        scen.info, spec, params, ParticleParams(), ugv, 4.0, np.random.default_rng(2)
    )
    judge.engine.set_belief(truth.occupancy == 1, truth.ct)
    wet = truth.hazard_mask(inflate=rosbot.FOOTPRINT_HALF[1])
    before = entered_water(judge.rollouts(np.repeat(raw[None], 256, axis=0), state), wet, spec)
    after = entered_water(judge.rollouts(np.repeat(refined[None], 256, axis=0), state), wet, spec)
    assert before.mean() > 0.05, "the raw route must be risky for the test to mean anything"
    assert after.mean() <= 0.5 * before.mean()
    assert np.array_equal(refined[0], raw[0]) and np.array_equal(refined[-1], raw[-1])


def test_a_diverged_sample_is_dropped_from_the_refinement_not_the_mission(near_the_pool):
    """One MPPI sample whose simulation blows up gets no weight; the refinement goes on."""
    scen, spec, truth, state, raw = near_the_pool
    params = mppi.MPPIParams(n_samples=16, n_iter=1)
    refiner = MppiRefiner(
        scen.info, spec, params, ParticleParams(), UgvParams(), 2.0, np.random.default_rng(1)
    )
    refiner.engine.set_belief(truth.occupancy == 1, truth.ct)
    reseed = refiner.engine.reseed

    def reseed_and_spoil(*args):
        reseed(*args)
        refiner.engine._qvel[5, :3] = 1e12  # absurd speed: MuJoCo resets it

    refiner.engine.reseed = reseed_and_spoil
    trajectories = refiner.rollouts(np.repeat(raw[None], 16, axis=0), state)
    assert np.isnan(trajectories[5]).all()
    assert np.isfinite(np.delete(trajectories, 5, axis=0)).all()
    costs = refiner.cost(truth)(trajectories, np.repeat(raw[None], 16, axis=0))
    assert costs[5] == np.inf and np.isfinite(np.delete(costs, 5)).all()
    assert np.isfinite(refiner.refine(truth, state, raw, budget=None)).all()
