"""The fidelity report: how the simulated robots behave, measured, with plots.

``sos-mj fidelity --out DIR`` writes ``DIR/fidelity.json``, ``DIR/fidelity.md`` and
PNG plots: the mud's speed and yaw-rate efficiency against C_t with its contact
duty and bounce, the speed ratio's convergence in the timestep, the virtual
particles against the world on the floor and across mud, their simulation speed,
and the Crazyflie's step response. The same measuring functions serve the physics
tests (tests/physics/test_mud.py, tests/sim/test_particles.py).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import logging
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np

from sos_mj import provenance
from sos_mj.files import write_json_atomic, write_text_atomic
from sos_mj.mapping.truth import grid_spec_for, rasterise
from sos_mj.scenario.load import Scenario, load_scenario
from sos_mj.sim import mud, paths, quadrotor, rosbot
from sos_mj.sim.particles import ParticleEngine, ParticleParams
from sos_mj.sim.world import World, touching, wheel_collision_geoms

log = logging.getLogger(__name__)

MUD_CTS = (0.2, 0.3, 0.5, 0.8, 1.0)
TIMESTEPS = (0.002, 0.001, 0.0005)  # s
SETTLE, MEASURE = 3.0, 4.0  # s of a held command before and while measuring
PARTICLE_SECONDS = 10.0  # s of the same closed loop for particles against the world
PARTICLE_CTS = (0.3, 0.5, 0.8)

ARENA = """<mujoco model="{name}">{custom}<worldbody>
  <geom name="floor" type="plane" size="{half[0]} {half[1]} 0.1"/>
  <site name="start" pos="{start} 0 0"/>
  <site name="goal" pos="{goal} 0 0"/>
  {mud}
</worldbody></mujoco>"""
MUD_PATCH = '<geom name="mud_field" type="box" pos="0 0 0.001" size="15.5 5.5 0.001"/>'
MUD_STRIP = '<geom name="mud_strip" type="box" pos="2 0 0.001" size="7.5 3 0.001"/>'


def _arena(name: str, half, start: float, goal: float, mud: str, ct: float | None):
    text = ARENA.format(
        name=name,
        custom=_custom(name, ct),
        half=half,
        start=start,
        goal=goal,
        mud="" if ct is None else mud,
    )
    return load_text(text)


def _custom(name: str, ct: float | None) -> str:
    return "" if ct is None else f'<custom><numeric name="ct_{name}" data="{ct}"/></custom>'


def load_text(text: str) -> Scenario:
    """A scenario from MJCF text (written to a temporary folder that is removed again)."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "scenario.xml"
        path.write_text(text)
        return load_scenario(path)


def mud_field(ct: float | None) -> Scenario:
    """A 32 × 12 m arena laid with one mud patch of efficiency ``ct`` (None: bare floor),
    the robot starting on it."""
    return _arena("mud_field", (16, 6), -13, 14, MUD_PATCH, ct)


def mud_strip(ct: float | None) -> Scenario:
    """A 16 × 16 m arena whose east part is a mud strip from x = −5.5 m; start at x = −6 m."""
    return _arena("mud_strip", (8, 8), -6, 6, MUD_STRIP, ct)


# ----------------------------------------------------------------------------- mud


@dataclasses.dataclass(frozen=True)
class Steady:
    """What a held (v, ω) command gives once settled."""

    speed: float  # m/s, mean planar speed
    yaw_rate: float  # rad/s, mean
    contact_duty: float  # lowest share of physics steps any driven wheel touched the mud
    z_std_mm: float  # std of the base height, mm
    floor_contacts: int  # physics steps on which a wheel touched the floor under the mud


def hold(
    scen: Scenario,
    v: float,
    omega: float,
    timestep: float | None = None,
    settle: float = SETTLE,
    measure: float = MEASURE,
) -> Steady:
    """Drive the terrain-blind command (v, ω) in a world of ``scen`` and measure it."""
    world = World(scen, with_uav=False)
    if timestep is not None:
        world.model.opt.timestep = timestep
        world.substeps = int(round(world.control_period / timestep))
    model, data = world.model, world.data
    patch = next((model.geom(p.footprint.name).id for p in scen.info.mud), None)
    floor = model.geom("floor").id
    wheels = wheel_collision_geoms(model)
    on_patch, z, floor_hits = np.zeros(len(wheels)), [], 0

    def watch(w: World) -> None:
        nonlocal floor_hits
        if patch is not None:
            on_patch[:] += touching(data, wheels, patch)
            floor_hits += int(touching(data, wheels, floor).sum())
        z.append(data.qpos[2])

    for _ in range(int(round(settle / world.control_period))):
        world.command_ugv(v, omega)
        world.step()
    yaw0, t0 = [world.ugv_pose()[2]], world.time
    path = 0.0
    for _ in range(int(round(measure / world.control_period))):
        before = world.ugv_pose()[:2]
        world.command_ugv(v, omega)
        world.step(observer=watch)
        path += float(np.linalg.norm(world.ugv_pose()[:2] - before))
        yaw0.append(world.ugv_pose()[2])
    elapsed = world.time - t0
    return Steady(
        speed=path / elapsed,
        yaw_rate=float(np.unwrap(yaw0)[-1] - yaw0[0]) / elapsed,
        contact_duty=float(on_patch.min() / len(z)) if patch is not None else float("nan"),
        z_std_mm=float(np.std(z) * 1000),
        floor_contacts=int(floor_hits),
    )


# the held (v, ω) commands of the mud table: straight, in place, a 1 m circle
STRAIGHT, IN_PLACE, CIRCLE = (0.5, 0.0), (0.0, 1.0), (0.5, 0.5)


def holds(scen: Scenario) -> dict[tuple[float, float], Steady]:
    """:func:`hold` of each of the mud table's commands in ``scen``."""
    return {command: hold(scen, *command) for command in (STRAIGHT, IN_PLACE, CIRCLE)}


def mud_table(floor: dict[tuple[float, float], Steady], cts=MUD_CTS) -> list[dict]:
    """Per C_t: straight speed ratio (0.5 m/s), yaw-rate ratio (1 rad/s in place and a 1 m
    circle at 0.5 m/s), the wheels' contact duty and the base's bounce; ``floor`` is
    :func:`holds` of the bare floor."""
    rows = []
    for ct in cts:
        mud = holds(mud_field(ct))
        straight = mud[STRAIGHT]
        rows.append(
            {
                "ct": ct,
                "speed_ratio": straight.speed / floor[STRAIGHT].speed,
                "yaw_rate_ratio": mud[IN_PLACE].yaw_rate / floor[IN_PLACE].yaw_rate,
                "circle_yaw_rate_ratio": mud[CIRCLE].yaw_rate / floor[CIRCLE].yaw_rate,
                "contact_duty": straight.contact_duty,
                "z_std_mm": straight.z_std_mm,
                "floor_contacts": straight.floor_contacts,
            }
        )
    return rows


def timestep_table(ct: float = 0.5) -> dict:
    return {
        "ct": ct,
        "mud_speed_ratio": {f"{dt:g}": mud.measure_ratio(ct, timestep=dt) for dt in TIMESTEPS},
    }


# ----------------------------------------------------------------------------- particles

Controller = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


def circle_controller(center, radius: float = 1.0, speed: float = 0.5) -> Controller:
    """Vectorised closed loop: feed-forward curvature plus radial and heading feedback."""

    def control(poses):
        dx, dy = poses[:, 0] - center[0], poses[:, 1] - center[1]
        tangent = np.arctan2(dy, dx) + np.pi / 2
        heading_err = np.angle(np.exp(1j * (tangent - poses[:, 2])))
        omega = speed / radius + 2.0 * heading_err + 2.0 * (np.hypot(dx, dy) - radius)
        return np.full(len(poses), speed), omega

    return control


def slalom_controller(goal) -> Controller:
    """Head for ``goal`` while weaving ±0.6 rad/s, so the loop turns and drives on mud."""

    def control(poses):
        bearing = np.arctan2(goal[1] - poses[:, 1], goal[0] - poses[:, 0])
        err = np.angle(np.exp(1j * (bearing - poses[:, 2])))
        weave = 0.6 * np.sign(np.sin(2.0 * poses[:, 0]))
        return np.full(len(poses), 0.6), np.clip(2.0 * err + weave, -1.5, 1.5)

    return control


def run_both(
    scen: Scenario,
    engine: ParticleEngine,
    seconds: float,
    control: Controller | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The world and the particles under one closed loop (a 1 m circle unless given).

    Returns the world's positions (k, 2) and the particles' (k, n, 2), one row per period.
    """
    world = World(scen, with_uav=False)
    start = world.ugv_pose()
    control = control or circle_controller((start[0], start[1] + 1.0))
    engine.reseed(*world.ugv_state(), world.command)
    truth, particles = [], []
    for _ in range(int(round(seconds / world.control_period))):
        v, omega = control(world.ugv_pose()[None])
        world.command_ugv(float(v[0]), float(omega[0]))
        world.step()
        truth.append(world.ugv_pose()[:2])
        particles.append(engine.advance(control))
    return np.array(truth), np.array(particles)


def engine_for(scen: Scenario, seed: int = 3, **overrides) -> ParticleEngine:
    """A particle engine on ``scen``'s arena, the UAV's map being the truth (mud included)."""
    spec = grid_spec_for(scen.info)
    engine = ParticleEngine(
        scen.info, spec, ParticleParams(**overrides), np.random.default_rng(seed)
    )
    truth = rasterise(scen.info, spec)
    engine.set_belief(truth.occupancy == 1, truth.ct)
    return engine


def particle_runs(seconds: float = PARTICLE_SECONDS) -> dict:
    """Noise-free particles against the world: a 1 m circle on the floor, and a slalom
    from the floor onto mud of each C_t. Returns trajectories keyed by run name."""
    runs = {}
    floor = mud_strip(None)
    runs["floor"] = run_both(
        floor, engine_for(floor, n_particles=1, sigma_v=0, sigma_omega=0), seconds
    )
    for ct in PARTICLE_CTS:
        scen = mud_strip(ct)
        engine = engine_for(scen, n_particles=1, sigma_v=0, sigma_omega=0)
        runs[f"mud {ct:g}"] = run_both(scen, engine, seconds, slalom_controller((7.0, 0.0)))
    return runs


def sim_speed_vs_world(seconds: float = 2.0) -> float:
    """A particle's simulated seconds per wall second over the world's (both robots, the
    UAV flying), on fig9 (mud, walls, water), one thread each."""
    scen = load_scenario(paths.SCENARIOS / "fig9_hazard_mud.xml")
    world = World(scen)
    world.command_uav(quadrotor.Setpoint(z=1.5, xy=tuple(scen.info.start[:2])))
    start = time.perf_counter()
    for _ in range(int(round(seconds / world.control_period))):
        world.command_ugv(0.5, 0.2)
        world.step()
    world_rate = seconds / (time.perf_counter() - start)
    engine = engine_for(scen, n_particles=64, nthread=1)
    engine.reseed(*world.ugv_state(), world.command)
    start = time.perf_counter()
    for _ in range(int(round(seconds / engine.params.control_period))):
        engine.advance(lambda p: (np.full(len(p), 0.5), np.full(len(p), 0.2)))
    particle_rate = engine.n * seconds / (time.perf_counter() - start)
    return particle_rate / world_rate


# ----------------------------------------------------------------------------- Crazyflie


def crazyflie_step(distance: float = 3.0, duration: float = 4.0) -> np.ndarray:
    """A ``distance`` m step in x at 1.5 m height from hover: rows [t, x, z]."""
    model = mujoco.MjModel.from_xml_path(str(paths.CRAZYFLIE_SCENE))
    data = mujoco.MjData(model)
    root = model.joint("root")
    qa, va = int(root.qposadr[0]), int(root.dofadr[0])
    data.qpos[qa + 2] = 1.5
    setpoint = quadrotor.Setpoint(z=1.5, xy=(distance, 0.0))
    rows = []
    for _ in range(int(round(duration / model.opt.timestep))):
        q, v = data.qpos[qa : qa + 7], data.qvel[va : va + 6]
        data.ctrl[:] = quadrotor.control(q[:3], v[:3], q[3:7], v[3:6], setpoint)
        mujoco.mj_step(model, data)
        rows.append([data.time, data.qpos[qa], data.qpos[qa + 2]])
    return np.array(rows)


# ----------------------------------------------------------------------------- report


SYSID_CTS = (0.2, 0.5, 0.8)


def calibration_fits():
    """The sysid fits behind the model's calibrated numbers: K(C_t) and the particles' rotor."""
    from sos_mj.sim import sysid_fit

    chatter = io.StringIO()  # sysid's optimiser prints its progress; keep it for the log
    with contextlib.redirect_stdout(chatter):
        fits = [sysid_fit.fit_mud_factor(ct) for ct in SYSID_CTS]
        fits.append(sysid_fit.fit_particle_armature())
    log.debug("%s", chatter.getvalue())
    return fits


def _calibration_doc(fits) -> dict:
    cts, ks = np.array(mud.CALIBRATION).T
    *muds, armature = fits
    return {
        "mud_k": [
            {
                "ct": ct,
                "k": f.value,
                "interval": f.interval,
                "table_k": float(np.interp(ct, cts, ks)),
            }
            for ct, f in zip(SYSID_CTS, muds, strict=True)
        ],
        "particle_armature": {
            "fitted": armature.value,
            "interval": armature.interval,
            "used": ParticleParams().wheel_armature,
        },
        "report": "sysid/",
    }


def measure() -> tuple[dict, dict]:
    """Every figure of the report: (the JSON document, the raw series for the plots)."""
    started = time.perf_counter()
    fits = calibration_fits()
    floor = holds(mud_field(None))
    mud_rows = mud_table(floor)
    steps = timestep_table()
    runs = particle_runs()
    errors = {name: float(np.linalg.norm(p[-1, 0] - t[-1])) for name, (t, p) in runs.items()}
    speed = sim_speed_vs_world()
    step = crazyflie_step()
    doc = {
        "mud": mud_rows,
        "timestep": steps,
        "particles": {
            "timestep": ParticleParams().timestep,
            "wheel_armature": ParticleParams().wheel_armature,
            "floor_cm_10s": 100 * errors["floor"],
            "mud_cm_10s": 100 * max(v for k, v in errors.items() if k != "floor"),
            "mud_cm_10s_by_ct": {k.split()[1]: 100 * v for k, v in errors.items() if k != "floor"},
            "sim_speed_vs_world": speed,
        },
        "drive": {
            "icr_coefficient": rosbot.ICR_COEFFICIENT,
            "floor_yaw_rate_in_place_at_1_rad_s": floor[IN_PLACE].yaw_rate,
        },
        "crazyflie": {
            "step_m": 3.0,
            "rise_95_s": float(step[np.argmax(step[:, 1] >= 0.95 * 3.0), 0]),
            "overshoot_m": float(step[:, 1].max() - 3.0),
            "height_error_max_m": float(np.abs(step[:, 2] - 1.5).max()),
        },
        "calibration": _calibration_doc(fits),
        **provenance.stamp(),
        "wall_time_s": 0.0,
    }
    doc["wall_time_s"] = time.perf_counter() - started
    return doc, {"runs": runs, "step": step, "fits": fits}


def write_report(out: Path) -> Path:
    """Measure, plot and write ``out/fidelity.json``, ``out/fidelity.md`` and the PNGs."""
    out.mkdir(parents=True, exist_ok=True)
    doc, series = measure()
    from sos_mj.sim import sysid_fit

    sysid_fit.write_report(series["fits"], out / "sysid")
    figures = draw(doc, series, out)
    write_json_atomic(out / "fidelity.json", doc)
    write_text_atomic(out / "fidelity.md", _markdown(doc, figures))
    return out / "fidelity.md"


def _markdown(doc: dict, figures: dict[str, str]) -> str:
    lines = [
        "# sos_mj fidelity report",
        "",
        f"Measured in {doc['wall_time_s']:.0f} s of wall time by `sos-mj fidelity`.",
        "",
        "## Mud",
        "",
        "Straight at 0.5 m/s; turning at 1 rad/s in place and on a 1 m circle at 0.5 m/s;"
        " ratios to the same command on the bare floor. Contact duty: the lowest share of"
        " physics steps any driven wheel touched the mud.",
        "",
        "| C_t | speed ratio | yaw-rate ratio (in place) | yaw-rate ratio (circle) |"
        " contact duty | base z std (mm) |",
        "|---|---|---|---|---|---|",
    ]
    for r in doc["mud"]:
        lines.append(
            f"| {r['ct']:g} | {r['speed_ratio']:.3f} | {r['yaw_rate_ratio']:.3f} |"
            f" {r['circle_yaw_rate_ratio']:.3f} | {r['contact_duty']:.3f} | {r['z_std_mm']:.4f} |"
        )
    lines += ["", f"![mud]({figures['mud']})", "", "## Timestep", ""]
    ts = doc["timestep"]
    lines.append(
        f"Speed ratio at C_t {ts['ct']:g}: "
        + ", ".join(f"{k} s → {v:.4f}" for k, v in ts["mud_speed_ratio"].items())
    )
    p = doc["particles"]
    lines += [
        "",
        f"![timestep]({figures['timestep']})",
        "",
        "## Virtual particles against the world",
        "",
        f"The particle model: the same ROSbot at a {1000 * p['timestep']:g} ms step (wheel"
        f" armature {p['wheel_armature']:g} kg m²), against the 2 ms world after 10 s of one"
        f" closed loop: floor {p['floor_cm_10s']:.2f} cm, across mud"
        f" {p['mud_cm_10s']:.2f} cm (worst of C_t {', '.join(p['mud_cm_10s_by_ct'])})."
        f" One particle simulates {p['sim_speed_vs_world']:.1f} × the world's simulated"
        " seconds per wall second (world: both robots, UAV flying, 2 ms).",
        "",
        f"![particles]({figures['particles']})",
        "",
        "## Drive and UAV",
        "",
        f"ICR coefficient {doc['drive']['icr_coefficient']:g}: turning in place at a commanded"
        f" 1 rad/s gives {doc['drive']['floor_yaw_rate_in_place_at_1_rad_s']:.3f} rad/s."
        f" Crazyflie 3 m step: 95 % in {doc['crazyflie']['rise_95_s']:.2f} s, overshoot"
        f" {100 * doc['crazyflie']['overshoot_m']:.1f} cm, height held within"
        f" {100 * doc['crazyflie']['height_error_max_m']:.1f} cm.",
        "",
        f"![crazyflie]({figures['crazyflie']})",
        "",
        "## Calibration (mujoco.sysid)",
        "",
        "Each calibrated number fitted with `mujoco.sysid` against the world model's own"
        " trajectories; sysid's reports are in `sysid/<fit>/report.html`.",
        "",
        "| fit | sysid value ± 95 % | in use |",
        "|---|---|---|",
    ]
    cal = doc["calibration"]
    for row in cal["mud_k"]:
        lines.append(
            f"| mud factor K at C_t {row['ct']:g} | {row['k']:.5f} ± {row['interval']:.1e} |"
            f" {row['table_k']:.5f} |"
        )
    arm = cal["particle_armature"]
    lines += [
        f"| particle wheel armature (kg m²) | {arm['fitted']:.5f} ± {arm['interval']:.5f} |"
        f" {arm['used']:g} |",
        "",
    ]
    return "\n".join(lines)


def draw(doc: dict, series: dict, out: Path) -> dict[str, str]:
    """The report's PNGs in ``out``; returns their file names by figure."""
    from sos_mj.experiments.plots import _figure, _save

    names = {}
    fig, ax = _figure(6.4, 4.0)
    cts = [r["ct"] for r in doc["mud"]]
    ax.plot([0, 1], [0, 1], color="0.7", lw=1, label="C_t (the paper's definition)")
    ax.plot(cts, [r["speed_ratio"] for r in doc["mud"]], "o-", label="speed, straight 0.5 m/s")
    ax.plot(cts, [r["yaw_rate_ratio"] for r in doc["mud"]], "s--", label="yaw rate, in place")
    ax.plot(
        cts, [r["circle_yaw_rate_ratio"] for r in doc["mud"]], "^:", label="yaw rate, 1 m circle"
    )
    ax.set(
        xlabel="terrain efficiency C_t",
        ylabel="on mud / on the floor",
        xlim=(0, 1.05),
        ylim=(0, 1.15),
        title="Mud: speed and turning scale with C_t",
    )
    ax.legend(loc="upper left", fontsize=8)
    names["mud"] = _save(fig, out / "mud_ratios.png").name

    fig, ax = _figure(5.0, 3.2)
    ratios = doc["timestep"]["mud_speed_ratio"]
    ax.semilogx([float(k) * 1000 for k in ratios], list(ratios.values()), "o-")
    ax.axhline(doc["timestep"]["ct"], color="0.7", lw=1)
    ax.set(
        xlabel="physics timestep (ms)",
        ylabel="speed ratio on mud",
        title=f"Convergence at C_t {doc['timestep']['ct']:g}",
        ylim=(doc["timestep"]["ct"] - 0.05, doc["timestep"]["ct"] + 0.05),
    )
    names["timestep"] = _save(fig, out / "timestep.png").name

    runs = series["runs"]
    fig = _figure(8.0, 6.0)[0]
    fig.clear()
    axes = fig.subplots(2, (len(runs) + 1) // 2).ravel()
    for ax, (name, (truth, particles)) in zip(axes, runs.items(), strict=True):
        ax.plot(truth[:, 0], truth[:, 1], color="k", lw=2, label="world (2 ms)")
        ax.plot(
            particles[:, 0, 0],
            particles[:, 0, 1],
            color="tab:orange",
            lw=1,
            label=f"particle ({1000 * doc['particles']['timestep']:g} ms)",
        )
        ax.set_aspect("equal", adjustable="datalim")
        ax.set(title=name, xlabel="x (m)", ylabel="y (m)")
    axes[0].legend(loc="best", fontsize=7)
    names["particles"] = _save(fig, out / "particles.png").name

    step = series["step"]
    fig, ax = _figure(5.0, 3.2)
    ax.plot(step[:, 0], step[:, 1], label="x (m)")
    ax.plot(step[:, 0], step[:, 2], label="z (m)")
    ax.axhline(3.0, color="0.7", lw=1)
    ax.set(xlabel="time (s)", ylabel="position (m)", title="Crazyflie: 3 m step at 1.5 m")
    ax.legend(fontsize=8)
    names["crazyflie"] = _save(fig, out / "crazyflie_step.png").name
    return names
