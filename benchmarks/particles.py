"""Virtual-particle, MPPI and mission speed, as ratios measured in one run.

    python benchmarks/particles.py [--json OUT]

1. Particle engine steps/s ÷ raw ``mujoco.rollout`` steps/s on the same belief
   model, batch (64) and threads (2): the cost of closed-loop stepping through
   ``mujoco.batch`` (target ≥ 0.9).
2. One MPPI refinement, 256 samples × 2 s horizon, on particle rollouts, against a raw
   ``mujoco.rollout`` of the same 256 × 2 s on the world's UGV model (the 2 ms fidelity
   model, same threads; target ≤ 0.15).
3. Real-time factor of a ``proposed`` mission on fig1_blocked, headless, against UGV Alone
   in the same world (target ≥ 0.5).

``--json OUT`` writes the figures: engine_over_rollout, mppi_ms, world_rollout_ms,
mppi_over_world_rollout, proposed_rtf, ugv_alone_rtf, proposed_over_ugv_alone.
"""

from __future__ import annotations

import argparse
import json
import time

from sos_mj.gl import choose_backend  # noqa: E402

choose_backend()

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from mujoco import rollout  # noqa: E402

from sos_mj.experiments.run import run_mission  # noqa: E402
from sos_mj.mapping.truth import grid_spec_for, rasterise  # noqa: E402
from sos_mj.planning import mppi  # noqa: E402
from sos_mj.sim import paths, rosbot, scenario  # noqa: E402
from sos_mj.sim.particles import ParticleEngine, ParticleParams  # noqa: E402
from sos_mj.sim.world import World  # noqa: E402

FIG1 = paths.SCENARIOS / "fig1_blocked.xml"
N, THREADS, PERIODS = 64, 2, 50


def engine_and_state():
    scen = scenario.load_scenario(FIG1)
    spec = grid_spec_for(scen.info)
    truth = rasterise(scen.info, spec)
    engine = ParticleEngine(scen.info, spec, ParticleParams(n_particles=N, nthread=THREADS))
    engine.set_belief(truth.occupancy == 1, truth.ct)
    world = World(scen, with_uav=False)
    return engine, *world.ugv_state()


def particle_steps_per_second(engine, qpos, qvel) -> float:
    engine.reseed(qpos, qvel, np.zeros(2))
    straight = lambda p: (np.full(len(p), 0.5), np.zeros(len(p)))  # noqa: E731
    start = time.perf_counter()
    for _ in range(PERIODS):
        engine.advance(straight)
    steps = N * PERIODS * engine._substeps
    return steps / (time.perf_counter() - start)


def rollout_steps_per_second(engine, qpos, qvel) -> float:
    model = engine.model
    data = [mujoco.MjData(model) for _ in range(THREADS)]
    d = mujoco.MjData(model)
    d.qpos[: len(qpos)], d.qvel[: len(qvel)] = qpos, qvel
    size = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    state = np.empty(size)
    mujoco.mj_getState(model, d, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    nstep = PERIODS * engine._substeps
    control = np.tile(rosbot.wheel_targets(0.5, 0.0), (N, nstep, 1))
    with rollout.Rollout(nthread=THREADS) as pool:
        start = time.perf_counter()
        pool.rollout([model] * N, data, np.tile(state, (N, 1)), control)
        elapsed = time.perf_counter() - start
    return N * nstep / elapsed


def mppi_refinement_ms() -> float:
    scen = scenario.load_scenario(paths.SCENARIOS / "fig9_hazard_mud.xml")
    spec = grid_spec_for(scen.info)
    truth = rasterise(scen.info, spec)
    params = ParticleParams(n_particles=256, nthread=THREADS)
    engine = ParticleEngine(scen.info, spec, params)
    engine.set_belief(truth.occupancy == 1, truth.ct)
    world = World(scen, with_uav=False)
    qpos, qvel = world.ugv_state()
    start_xy = world.ugv_pose()[:2]
    route = np.array([start_xy, start_xy + [0.5, 0.0], start_xy + [1.0, 0.2]])
    periods = int(round(2.0 / params.control_period))

    def rollout_fn(perturbed):
        engine.reseed(qpos, qvel, np.zeros(2))
        out = np.empty((len(perturbed), periods, 2))
        target = perturbed[:, -1]
        for k in range(periods):
            out[:, k] = engine.advance(
                lambda p: (np.full(len(p), 0.5), np.arctan2(*(target - p[:, :2]).T[::-1]) - p[:, 2])
            )
        return out

    cost = mppi.WaypointCost.from_params(
        lambda xy: np.zeros(xy.shape[:-1], bool),
        lambda xy: np.zeros(xy.shape[:-1], bool),
        lambda xy: np.ones(xy.shape[:-1]),
        mppi.MPPIParams(),
    )
    start = time.perf_counter()
    mppi.refine_waypoints(
        route, rollout_fn, cost, mppi.MPPIParams(n_iter=1), np.random.default_rng(0)
    )
    return (time.perf_counter() - start) * 1e3


def world_rollout_ms(samples: int = 256, horizon: float = 2.0) -> float:
    """Raw ``mujoco.rollout`` of ``samples`` × ``horizon`` s on the world's UGV model."""
    scen = scenario.load_scenario(paths.SCENARIOS / "fig9_hazard_mud.xml")
    model = World(scen, with_uav=False).model
    data = [mujoco.MjData(model) for _ in range(THREADS)]
    d = mujoco.MjData(model)
    size = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    state = np.empty(size)
    mujoco.mj_getState(model, d, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    nstep = int(round(horizon / model.opt.timestep))
    control = np.tile(rosbot.wheel_targets(0.5, 0.0), (samples, nstep, 1))
    with rollout.Rollout(nthread=THREADS) as pool:
        start = time.perf_counter()
        pool.rollout([model] * samples, data, np.tile(state, (samples, 1)), control)
        return (time.perf_counter() - start) * 1e3


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="write the figures to this JSON file")
    args = parser.parse_args(argv)
    engine, qpos, qvel = engine_and_state()
    ours = particle_steps_per_second(engine, qpos, qvel)
    raw = rollout_steps_per_second(engine, qpos, qvel)
    print(f"particle engine           {ours:10.0f} steps/s")
    print(f"raw mujoco.rollout        {raw:10.0f} steps/s")
    ratio = ours / raw
    print(f"ratio engine / rollout    {ratio:10.2f}    target >= 0.9: {_verdict(ratio >= 0.9)}")
    ms = mppi_refinement_ms()
    world_ms = world_rollout_ms()
    over = ms / world_ms
    print(f"MPPI 256 x 2 s, 1 iter    {ms:10.0f} ms")
    print(
        f"  raw rollout, world UGV  {world_ms:10.0f} ms     MPPI / that: {over:.3f}"
        f"    target <= 0.15: {_verdict(over <= 0.15)}"
    )
    rtf = run_mission(FIG1, "proposed", seed=0).realtime_factor
    # the same world and UGV without the UAV's brain: a ceiling for any UAV strategy
    alone = run_mission(FIG1, "ugv_alone", seed=0).realtime_factor
    print(f"proposed on fig1 RTF      {rtf:10.2f} x")
    print(
        f"  ugv_alone on fig1 RTF   {alone:10.2f} x    proposed / ugv_alone: {rtf / alone:.2f}"
        f"    target >= 0.5: {_verdict(rtf / alone >= 0.5)}"
    )
    figures = {
        "engine_over_rollout": ratio,
        "mppi_ms": ms,
        "world_rollout_ms": world_ms,
        "mppi_over_world_rollout": over,
        "proposed_rtf": rtf,
        "ugv_alone_rtf": alone,
        "proposed_over_ugv_alone": rtf / alone,
    }
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=2)
            f.write("\n")
    return figures


def _verdict(met: bool) -> str:
    return "met" if met else "NOT met"


if __name__ == "__main__":
    main()
