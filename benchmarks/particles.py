"""Virtual-particle, MPPI and mission speed, as ratios measured in one run.

    python benchmarks/particles.py [--json OUT]

1. Particle engine steps/s ÷ raw ``mujoco.rollout`` steps/s on the same belief
   model, batch (64) and threads (2), under the same wheel targets (those the engine's
   noisy closed loop applied, replayed open loop): the cost of closed-loop stepping
   through ``mujoco.batch`` (target ≥ 0.9); each side the best of five runs, interleaved.
2. One MPPI refinement, 256 samples × 2 s horizon, on particle rollouts, against a raw
   ``mujoco.rollout`` of the same 256 × 2 s on the world's UGV model (the 2 ms fidelity
   model, same threads; target ≤ 0.15); each the best of five runs, interleaved.
3. Real-time factor of a ``proposed`` mission on fig1_blocked, headless, against UGV Alone
   in the same world (target ≥ 0.5), and the same on a 30 × 20 m arena drawn by the
   generator (seed 1: 24 obstacles, 5 mud patches, 4 pools). Each mission runs twice,
   interleaved with the other strategy's, and each strategy's faster run counts.
4. The ceiling of that ratio: the real-time factor Proposed would reach if the UAV's
   flight, camera and thinking cost nothing but its particles' MuJoCo steps (prediction
   and MPPI, counted in the mission), stepped at the raw rollout's rate of item 1, on top
   of UGV Alone's cost per simulated second. No Python, planner or sensor can beat it
   without fewer or cheaper particle steps.

``--json OUT`` writes the figures: engine_over_rollout, mppi_ms, world_rollout_ms,
mppi_over_world_rollout, proposed_rtf, ugv_alone_rtf, proposed_over_ugv_alone (fig1), and
large_proposed_rtf, large_ugv_alone_rtf, large_proposed_over_ugv_alone (30 × 20 m);
raw_rollout_steps_per_s, particle_steps, proposed_ceiling_over_ugv_alone and their
large_ twins (item 4); code_version, the code measured (``sos_mj.provenance``).
``--markdown`` prints the README's benchmark rows made from the figures
(:func:`table_rows`); ``benchmarks/particles.json`` holds the run the README quotes, and
``tests/test_readme.py`` checks that the README's rows are the ones it gives.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from unittest import mock

from sos_mj.gl import choose_backend  # noqa: E402

choose_backend()

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from mujoco import rollout  # noqa: E402

from sos_mj import provenance  # noqa: E402
from sos_mj.experiments.generate import generate_scenario  # noqa: E402
from sos_mj.experiments.run import run_mission  # noqa: E402
from sos_mj.files import write_json_atomic  # noqa: E402
from sos_mj.mapping.truth import grid_spec_for, rasterise  # noqa: E402
from sos_mj.planning import mppi  # noqa: E402
from sos_mj.scenario.load import load_scenario  # noqa: E402
from sos_mj.sim import paths, rosbot  # noqa: E402
from sos_mj.sim.particles import ParticleEngine, ParticleParams  # noqa: E402
from sos_mj.sim.world import World  # noqa: E402

FIG1 = paths.SCENARIOS / "fig1_blocked.xml"
N, THREADS, PERIODS = 64, 2, 50
REPEATS = 5  # timings of the engine and MPPI ratios, each side's best
MISSION_REPEATS = 2  # runs of each mission, each strategy's fastest (realtime_factors)


def engine_and_state():
    scen = load_scenario(FIG1)
    spec = grid_spec_for(scen.info)
    truth = rasterise(scen.info, spec)
    engine = ParticleEngine(scen.info, spec, ParticleParams(n_particles=N, nthread=THREADS))
    # fig1's obstacles, and floor everywhere: the raw rollout below runs one model for all
    # particles, so the engine's particles must all stand on the same ground
    engine.set_belief(truth.occupancy == 1, np.ones_like(truth.ct))
    world = World(scen, with_uav=False)
    return engine, *world.ugv_state()


def particle_steps_per_second(engine, qpos, qvel) -> tuple[float, np.ndarray]:
    """The engine's closed loop (a straight drive, with eq. 8's noise on every command);
    returns steps/s and the wheel targets it applied, (N, PERIODS, nu)."""
    engine.reseed(qpos, qvel, np.zeros(2))
    straight = lambda p: (np.full(len(p), 0.5), np.zeros(len(p)))  # noqa: E731
    applied = []
    start = time.perf_counter()
    for _ in range(PERIODS):
        engine.advance(straight)
        applied.append(engine._ctrl.copy())
    steps = N * PERIODS * engine._substeps
    return steps / (time.perf_counter() - start), np.stack(applied, axis=1)


def rollout_steps_per_second(engine, qpos, qvel, applied: np.ndarray) -> float:
    """Raw ``mujoco.rollout`` of the same N × PERIODS periods under the same wheel targets
    (held over each period's substeps): the same physics without the closed loop."""
    model = engine.model
    data = [mujoco.MjData(model) for _ in range(THREADS)]
    d = mujoco.MjData(model)
    d.qpos[: len(qpos)], d.qvel[: len(qvel)] = qpos, qvel
    size = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    state = np.empty(size)
    mujoco.mj_getState(model, d, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    nstep = PERIODS * engine._substeps
    control = np.repeat(applied, engine._substeps, axis=1)  # (N, nstep, nu)
    assert control.shape[1] == nstep
    with rollout.Rollout(nthread=THREADS) as pool:
        start = time.perf_counter()
        pool.rollout([model] * N, data, np.tile(state, (N, 1)), control)
        elapsed = time.perf_counter() - start
    return N * nstep / elapsed


def mppi_refinement_ms() -> float:
    scen = load_scenario(paths.SCENARIOS / "fig9_hazard_mud.xml")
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
    scen = load_scenario(paths.SCENARIOS / "fig9_hazard_mud.xml")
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
    parser.add_argument(
        "--markdown", action="store_true", help="print the README's table rows of the figures"
    )
    args = parser.parse_args(argv)
    engine, qpos, qvel = engine_and_state()
    # best of REPEATS for both sides, as for MPPI below: 50 periods take a fifth of a
    # second, so one run is at the mercy of whatever else the machine does; interleaved,
    # because on a shared (virtual) machine the time stolen from it comes and goes within
    # seconds, and all runs of one side, then all of the other, can fall in two phases
    ours, raw = 0.0, 0.0
    for _ in range(REPEATS):
        steps_per_s, applied = particle_steps_per_second(engine, qpos, qvel)
        ours = max(ours, steps_per_s)
        raw = max(raw, rollout_steps_per_second(engine, qpos, qvel, applied))
    print(f"particle engine           {ours:10.0f} steps/s")
    print(f"raw mujoco.rollout        {raw:10.0f} steps/s")
    ratio = ours / raw
    print(f"ratio engine / rollout    {ratio:10.2f}    target >= 0.9: {_verdict(ratio >= 0.9)}")
    # best of REPEATS for both sides, as timeit takes it: the shortest run is the one least
    # disturbed by whatever else the machine does
    ms, world_ms = np.inf, np.inf
    for _ in range(REPEATS):
        ms, world_ms = min(ms, mppi_refinement_ms()), min(world_ms, world_rollout_ms())
    over = ms / world_ms
    print(f"MPPI 256 x 2 s, 1 iter    {ms:10.0f} ms")
    print(
        f"  raw rollout, world UGV  {world_ms:10.0f} ms     MPPI / that: {over:.3f}"
        f"    target <= 0.15: {_verdict(over <= 0.15)}"
    )
    fig1 = realtime_factors(FIG1, "fig1")
    with tempfile.TemporaryDirectory() as folder:
        large = Path(folder) / "arena_30x20.xml"
        large.write_text(large_arena_text())
        large_run = realtime_factors(large, "30x20")
    (rtf, alone, steps, _), (large_rtf, large_alone, large_steps, _) = fig1, large_run
    ceiling, large_ceiling = ceiling_ratio(fig1, raw), ceiling_ratio(large_run, raw)
    print(
        f"ceiling of proposed / ugv_alone at raw particle steps: fig1 {ceiling:.2f}, "
        f"30x20 {large_ceiling:.2f}"
    )
    figures = {
        "engine_over_rollout": ratio,
        "mppi_ms": ms,
        "world_rollout_ms": world_ms,
        "mppi_over_world_rollout": over,
        "proposed_rtf": rtf,
        "ugv_alone_rtf": alone,
        "proposed_over_ugv_alone": rtf / alone,
        "large_proposed_rtf": large_rtf,
        "large_ugv_alone_rtf": large_alone,
        "large_proposed_over_ugv_alone": large_rtf / large_alone,
        "raw_rollout_steps_per_s": raw,
        "particle_steps": steps,
        "proposed_ceiling_over_ugv_alone": ceiling,
        "large_particle_steps": large_steps,
        "large_proposed_ceiling_over_ugv_alone": large_ceiling,
        "code_version": provenance.code_version(),  # the code measured (sos_mj.provenance)
    }
    if args.json:  # whole or not at all: a run cut short leaves the last file as it was
        write_json_atomic(args.json, figures)
    if args.markdown:
        print("\n".join(table_rows(figures)))
    return figures


def table_rows(figures: dict) -> list[str]:
    """The README's benchmark table rows (Markdown) of one run's figures, each with its
    target and whether it is met."""
    f = figures

    def row(what: str, figure: str, target: str, met: bool) -> str:
        return f"| {what} | {figure} | {target}, {_verdict(met)} |"

    return [
        row(
            "`benchmarks/particles.py` particle engine ÷ raw `mujoco.rollout`, 64 sims, 2 threads",
            f"{f['engine_over_rollout']:.2f}",
            "≥ 0.9",
            f["engine_over_rollout"] >= 0.9,
        ),
        row(
            "`benchmarks/particles.py` one MPPI refinement, 256 samples × 2 s ÷ a raw rollout "
            "of the same on the world's UGV model",
            f"{f['mppi_over_world_rollout']:.3f} ({f['mppi_ms']:.0f} ms ÷ "
            f"{f['world_rollout_ms']:.0f} ms)",
            "≤ 0.15",
            f["mppi_over_world_rollout"] <= 0.15,
        ),
        row(
            "`benchmarks/particles.py` `proposed` ÷ `ugv_alone` real-time factor, fig1",
            f"{f['proposed_over_ugv_alone']:.2f} ({f['proposed_rtf']:.1f}× ÷ "
            f"{f['ugv_alone_rtf']:.1f}×)",
            "≥ 0.5",
            f["proposed_over_ugv_alone"] >= 0.5,
        ),
        row(
            "`benchmarks/particles.py` `proposed` ÷ `ugv_alone` real-time factor, 30 × 20 m arena",
            f"{f['large_proposed_over_ugv_alone']:.2f} ({f['large_proposed_rtf']:.1f}× ÷ "
            f"{f['large_ugv_alone_rtf']:.1f}×)",
            "≥ 0.5",
            f["large_proposed_over_ugv_alone"] >= 0.5,
        ),
        "| `benchmarks/particles.py` ceiling of that ratio: Proposed's flight, camera and "
        "thinking free but for its particles' MuJoCo steps (prediction and MPPI) at the raw "
        "rollout's rate, fig1 / 30 × 20 m arena | "
        f"{f['proposed_ceiling_over_ugv_alone']:.2f} / "
        f"{f['large_proposed_ceiling_over_ugv_alone']:.2f} "
        f"({f['particle_steps'] / 1e3:.0f}k / {f['large_particle_steps'] / 1e3:.0f}k steps at "
        f"{f['raw_rollout_steps_per_s'] / 1e3:.0f}k steps/s) | — (bounds the row above) |",
    ]


def large_arena_text() -> str:
    """The 30 × 20 m arena: always the same text for seed 1 (the generator is seeded)."""
    return generate_scenario(
        1, size=(30.0, 20.0), n_obstacles=24, n_mud=5, n_water=4, name="arena_30x20"
    )


def realtime_factors(path, label: str) -> tuple[float, float, int, float]:
    """Real-time factors of proposed and of ugv_alone (the world without the UAV's brain:
    a ceiling for any UAV strategy) on the scenario at ``path``, seed 0, the MuJoCo steps
    proposed's particle engines took and its mission time, s.

    Each strategy's mission runs MISSION_REPEATS times, interleaved, and its fastest run
    counts: the first run in a process pays numba's one-time loads of compiled functions
    from its cache, and whichever strategy ran first would pay them for the planners both
    share. The repeats are the same mission, bit for bit (checked)."""
    rtf, alone, first = 0.0, 0.0, None
    for _ in range(MISSION_REPEATS):
        proposed, steps = _proposed_mission(path)
        if first is None:
            first = (proposed.mission_time_s, steps)
        elif (proposed.mission_time_s, steps) != first:
            raise RuntimeError(f"{label}: a repeated proposed mission differs from the first")
        rtf = max(rtf, proposed.realtime_factor)
        alone = max(alone, run_mission(path, "ugv_alone", seed=0).realtime_factor)
    print(f"proposed on {label:6s} RTF   {rtf:10.2f} x    particle steps {steps}")
    print(
        f"  ugv_alone on {label:6s} RTF {alone:8.2f} x    proposed / ugv_alone: {rtf / alone:.2f}"
        f"    target >= 0.5: {_verdict(rtf / alone >= 0.5)}"
    )
    return rtf, alone, steps, proposed.mission_time_s


def _proposed_mission(path):
    """A proposed mission on ``path``, seed 0, and the MuJoCo steps its particle engines
    (prediction and MPPI) took."""
    engines = []
    build = ParticleEngine.__init__

    def recording_build(self, *args, **kwargs):
        build(self, *args, **kwargs)
        engines.append(self)

    with mock.patch.object(ParticleEngine, "__init__", recording_build):
        result = run_mission(path, "proposed", seed=0)
    return result, sum(engine.steps_taken for engine in engines)


def ceiling_ratio(run: tuple[float, float, int, float], raw_steps_per_s: float) -> float:
    """Proposed ÷ UGV Alone real-time factor if Proposed's T simulated seconds cost UGV
    Alone's wall time for them, T ÷ alone, plus its S particle steps at the raw rollout's
    rate: T ÷ (T ÷ alone + S ÷ raw) ÷ alone = 1 ÷ (1 + alone · S ÷ (raw · T))."""
    _, alone, steps, seconds = run
    return 1.0 / (1.0 + alone * steps / (raw_steps_per_s * seconds))


def _verdict(met: bool) -> str:
    return "met" if met else "not met"


if __name__ == "__main__":
    main()
