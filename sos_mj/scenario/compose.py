"""World composition: a loaded scenario made into the simulated MuJoCo world.

:func:`build_world` composes the full world of a :class:`~sos_mj.scenario.load.Scenario`:
the solver settings below (:func:`set_options`), the shared materials (:func:`add_assets`),
the scenario's floor, obstacles, mud and water styled and laid on the floor
(:func:`style_scenario_geoms`), the arena's boundary walls (:func:`add_walls`), lights,
cameras and the goal marker, and both robots attached at ``start``
(:func:`attach_rosbot`, :func:`attach_crazyflie`) on the ground they start on
(:func:`start_lift`). The parts are public: the particle engine's belief world
(:mod:`sos_mj.sim.particles`) is built from the same options, assets, walls and ROSbot.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

from sos_mj.scenario.format import FLOOR
from sos_mj.scenario.load import Ground, Scenario
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sim import groups, mud, paths

# Solver settings of every sos_mj world (documented in README, "Physics").
TIMESTEP = 0.002  # s; divides the 0.1 s control period
INTEGRATOR = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
AIR_DENSITY = 1.225  # kg/m³, sea level
AIR_VISCOSITY = 1.8e-5  # Pa·s

SLAB = 0.0005  # m, half thickness of the mud and water slabs laid on the floor
WALL_HEIGHT = 0.3  # m, arena boundary walls
WALL_THICKNESS = 0.05  # m
UAV_PERCH = 0.0425 + 0.068 + 0.04 + 0.0105  # m, Crazyflie body resting on the ROSbot's LiDAR

# Collision bits: bit 0 the world and the UGV, bit 1 the UAV (contype 2, conaffinity 1).
WORLD_CONTYPE, WORLD_CONAFFINITY = 1, 3


@dataclasses.dataclass(frozen=True)
class WorldOptions:
    """Choices for composing a world from a scenario."""

    with_uav: bool = True  # attach the Crazyflie (particle worlds leave it out)
    walls: bool = True  # add the arena's boundary walls


def build_world(scenario: Scenario, options: WorldOptions = WorldOptions()) -> mujoco.MjSpec:
    """The full simulated world of a scenario, as an uncompiled MjSpec."""
    spec = scenario.spec()
    info = scenario.info
    set_options(spec)
    add_assets(spec)
    ground = scenario.ground
    style_scenario_geoms(spec, info, ground)
    if options.walls:
        add_walls(spec, info)
    add_lights_and_cameras(spec, info, ground)
    lift = start_lift(info, ground)
    attach_rosbot(spec, info, lift)
    if options.with_uav:
        attach_crazyflie(spec, info, lift)
    return spec


def compile_world(scenario: Scenario, options: WorldOptions = WorldOptions()) -> mujoco.MjModel:
    """The full simulated world of a scenario, compiled."""
    return build_world(scenario, options).compile()


def set_options(spec: mujoco.MjSpec) -> None:
    """The solver, air and rendering settings of every sos_mj world."""
    opt = spec.option
    opt.timestep = TIMESTEP
    opt.integrator = INTEGRATOR
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    opt.iterations = 50
    opt.tolerance = 1e-10
    opt.density = AIR_DENSITY
    opt.viscosity = AIR_VISCOSITY
    spec.visual.global_.offwidth = 1920
    spec.visual.global_.offheight = 1080
    spec.visual.quality.shadowsize = 2048
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.5, 0.5, 0.5]
    spec.visual.headlight.specular = [0.0, 0.0, 0.0]


def add_assets(spec: mujoco.MjSpec) -> None:
    """The sky, floor, obstacle, mud, water and goal materials (names ``sos_…``)."""
    spec.add_texture(
        name="sos_sky",
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.55, 0.70, 0.90],
        rgb2=[0.15, 0.20, 0.30],
        width=256,
        height=1536,
    )
    spec.add_texture(
        name="sos_floor_tex",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.78, 0.76, 0.70],
        rgb2=[0.72, 0.70, 0.64],
        width=256,
        height=256,
    )
    floor = spec.add_material(name="sos_floor", texrepeat=[1, 1], texuniform=True)
    floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "sos_floor_tex"
    spec.add_material(name="sos_obstacle", rgba=[0.30, 0.30, 0.32, 1])
    # earth-brown mud speckled with clods, 0.5 m per texture tile
    spec.add_texture(
        name="sos_mud_tex",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_FLAT,
        mark=mujoco.mjtMark.mjMARK_RANDOM,
        random=0.3,
        rgb1=[0.66, 0.47, 0.29],
        markrgb=[0.42, 0.28, 0.16],
        width=24,
        height=24,
    )
    mud_mat = spec.add_material(name="sos_mud", texrepeat=[2, 2], texuniform=True)
    mud_mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "sos_mud_tex"
    spec.add_material(name="sos_water", rgba=[0.12, 0.42, 0.95, 0.55], specular=0.6, shininess=0.8)
    spec.add_material(name="sos_goal", rgba=[0.10, 0.80, 0.20, 0.6])


def style_scenario_geoms(spec: mujoco.MjSpec, info: ScenarioInfo, ground: Ground) -> None:
    """Style the scenario's floor, obstacles, mud and water; lay mud and water on the floor
    as thin slabs, mud with the contact of its C_t, water without contact."""
    mud_ct = {p.footprint.name: p.ct for p in info.mud}
    water = {w.name for w in info.water}
    obstacles = {o.name for o in info.obstacles}
    for geom in spec.geoms:
        if geom.name == FLOOR:
            style_floor(geom)
        elif geom.name in mud_ct:
            _flatten(geom, ground.slabs[geom.name])
            mud.style(mud.contact_for(mud_ct[geom.name]), geom)
            geom.group = groups.TERRAIN
            geom.material = "sos_mud"
            # paler for milder mud, so a video shows C_t at a glance (tints the texture)
            shade = 0.6 + 0.4 * mud_ct[geom.name]
            geom.rgba = [shade, shade, shade, 1]
        elif geom.name in water:
            _flatten(geom, ground.slabs[geom.name])
            geom.group, geom.contype, geom.conaffinity = groups.TERRAIN, 0, 0
            geom.material = "sos_water"
        elif geom.name in obstacles:
            style_obstacle(geom)


def style_floor(geom: mujoco.MjsGeom) -> None:
    """The floor's look, geom group and contact (plain ground, :data:`sos_mj.sim.mud.FLOOR`)."""
    mud.style(mud.FLOOR, geom)
    geom.group = groups.FLOOR
    geom.material = "sos_floor"


def style_obstacle(geom: mujoco.MjsGeom) -> None:
    """An obstacle's group (the one the LiDAR sees), collision bits and look (its own
    material, if it has one)."""
    geom.group, geom.contype, geom.conaffinity = groups.OBSTACLE, WORLD_CONTYPE, WORLD_CONAFFINITY
    geom.material = geom.material or "sos_obstacle"


def _flatten(geom, base: float) -> None:
    """Lay a mud or water geom on the floor (its bottom at ``base``) as a thin slab the wheels
    roll onto."""
    geom.pos = [geom.pos[0], geom.pos[1], base + SLAB]
    if geom.type == mujoco.mjtGeom.mjGEOM_BOX:
        geom.size = [geom.size[0], geom.size[1], SLAB]
    elif geom.type == mujoco.mjtGeom.mjGEOM_CYLINDER:
        geom.size = [geom.size[0], SLAB, 0]
    elif geom.type in (mujoco.mjtGeom.mjGEOM_SPHERE, mujoco.mjtGeom.mjGEOM_ELLIPSOID):
        rx = geom.size[0]
        ry = geom.size[1] if geom.type == mujoco.mjtGeom.mjGEOM_ELLIPSOID else rx
        geom.type = mujoco.mjtGeom.mjGEOM_ELLIPSOID
        geom.size = [rx, ry, SLAB]


def add_walls(spec: mujoco.MjSpec, info: ScenarioInfo) -> None:
    """The arena's four boundary walls, just outside its bounds."""
    x0, x1, y0, y1 = info.bounds
    t, h = WALL_THICKNESS, WALL_HEIGHT
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    hx, hy = 0.5 * (x1 - x0) + 2 * t, 0.5 * (y1 - y0)
    walls = {
        "boundary_north": ([cx, y1 + t, h], [hx, t, h]),
        "boundary_south": ([cx, y0 - t, h], [hx, t, h]),
        "boundary_east": ([x1 + t, cy, h], [t, hy, h]),
        "boundary_west": ([x0 - t, cy, h], [t, hy, h]),
    }
    for name, (pos, size) in walls.items():
        spec.worldbody.add_geom(
            name=name,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=pos,
            size=size,
            group=groups.OBSTACLE,
            contype=WORLD_CONTYPE,
            conaffinity=WORLD_CONAFFINITY,
            material="sos_obstacle",
            rgba=[0.45, 0.45, 0.48, 1],
        )


def add_lights_and_cameras(spec: mujoco.MjSpec, info: ScenarioInfo, ground: Ground) -> None:
    """The sun, the top-down ``overview`` camera framing the arena, and the goal marker."""
    x0, x1, y0, y1 = info.bounds
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    spec.worldbody.add_light(
        name="sun",
        pos=[cx, cy, 10],
        dir=[0.2, 0.3, -1],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        diffuse=[0.6, 0.6, 0.6],
        castshadow=False,
    )
    # top-down: fit the arena (with walls) in a 4:3 frame
    fovy = 45.0
    aspect = 4.0 / 3.0
    half_w, half_d = 0.5 * (x1 - x0) + 0.2, 0.5 * (y1 - y0) + 0.2
    tan = math.tan(math.radians(fovy / 2))
    height = max(half_d / tan, half_w / (aspect * tan))
    spec.worldbody.add_camera(name="overview", pos=[cx, cy, height], quat=[1, 0, 0, 0], fovy=fovy)
    spec.worldbody.add_site(
        name="goal_marker",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        pos=[*info.goal, ground.goal + 0.002],
        size=[0.2, 0.002, 0],
        material="sos_goal",
        group=groups.ROBOT_VISUAL,
    )


def start_lift(info: ScenarioInfo, ground: Ground) -> float:
    """Height (m) of the ground the robots start on: the floor, or a mud slab's top."""
    start = np.array(info.start[:2])
    lift = ground.start
    for patch in info.mud:
        if patch.footprint.contains(start):
            lift = max(lift, ground.slabs[patch.footprint.name] + 2 * SLAB)
    return lift


def attach_rosbot(spec: mujoco.MjSpec, info: ScenarioInfo, lift: float) -> None:
    """The ROSbot (prefix ``rosbot/``) at the start pose on ground ``lift`` m high, with its
    ``chase`` camera."""
    robot = mujoco.MjSpec.from_file(str(paths.ROSBOT_XML))
    x, y, yaw = info.start
    frame = spec.worldbody.add_frame(pos=[x, y, lift], quat=_yaw_quat(yaw))
    body = frame.attach_body(robot.body("base"), "rosbot/", "")
    # chase camera: behind and above, looking along the robot's heading
    body.add_camera(name="chase", pos=[-1.8, 0, 1.0], xyaxes=[0, -1, 0, 0.252, 0, 0.968], fovy=60)


def attach_crazyflie(spec: mujoco.MjSpec, info: ScenarioInfo, lift: float) -> None:
    """The Crazyflie (prefix ``crazyflie/``) perched on the ROSbot at the start."""
    quad = mujoco.MjSpec.from_file(str(paths.CRAZYFLIE_XML))
    x, y, yaw = info.start
    # the Crazyflie model's body sits 0.1 m above its frame
    frame = spec.worldbody.add_frame(pos=[x, y, lift + UAV_PERCH - 0.1], quat=_yaw_quat(yaw))
    frame.attach_body(quad.body("body"), "crazyflie/", "")


def _yaw_quat(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
