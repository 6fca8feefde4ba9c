"""``sos-mj calibrate BAG --scenario PATH [--out DIR]``: C_t per mud patch and the drive.

The bag's commands (``/ugv/cmd_vel``, or a real ROSbot's ``/cmd_vel``) and odometry
(the first of :data:`ODOM_TOPICS` it holds) are fitted with ``mujoco.sysid`` on the
scenario's own MuJoCo world (:func:`sos_mj.scenario.compose.build_world`, without the UAV,
which touches the UGV only while perched at the start), one sysid Parameter per mud patch whose
modifier writes that geom's contact (:func:`sos_mj.sim.mud.contact_for`, the calibrated
K(C_t) of :mod:`sos_mj.sim.mud`).

Multiple shooting (as :func:`sos_mj.sim.sysid_fit.fit_particle_armature`): the log is cut
into windows of ``window`` s; a window counts for a patch when the robot's whole
footprint stays on that patch and it is driven (it tells nothing about C_t otherwise).
Each window starts from the logged pose and twist (height and tilt at rest on the
patch, wheels at the speed of the command in force) and runs under the logged commands
(wheel servo targets of :func:`sos_mj.sim.rosbot.wheel_targets`); the residual compares,
at the odometry's times after ``settle`` s, the planar position relative to the window's
start (divided by 0.02 m), the forward speed (by 0.05 m/s) and the yaw rate (by
0.2 rad/s). sysid's 95 % interval gives ``low`` and ``high``.

Where the log also drives the robot on plain floor (its whole footprint off every mud
patch and pool), the drive itself is fitted too, from those windows: its *speed response*
(the share of a commanded speed the wheels deliver: a scale on the wheel servos' gear,
worn or other tyres, another motor) and its *yaw response* through the floor's sliding
friction μ (what skid steering scrubs against, which sets how far a commanded turn
rate is met; the model's floor has 0.6). Each shares the C_t fit's residual, so the mud
is measured against the fitted floor.

Odometry in a frame other than ``map`` (a real robot's ``odom``, which starts where the
robot does) is placed at the scenario's start pose. Patches the robot never crossed are
listed as ``unobserved`` and keep their scenario value in the fitted scenario file.

Outputs in DIR: ``calibration.json`` (``{"ct": {"<mud geom name>": {"value": v, "low": a,
"high": b, "windows": n}}, "unobserved": [...], "drive": {"speed_response": {...},
"floor_friction": {...}} (empty without floor windows), ...}``), ``<scenario>_calibrated.xml``
(the scenario with ``ct_<name>`` numerics set to the fitted values) and ``sysid/``
(sysid's ``save_results`` files and its HTML report).
"""

from __future__ import annotations

import dataclasses
import logging
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
from mujoco import sysid

from sos_mj import provenance
from sos_mj.files import check_output_dir, write_json_atomic, write_text_atomic
from sos_mj.interop.bag import read_bag, topic_types
from sos_mj.scenario import compose
from sos_mj.scenario.load import Scenario, load_scenario
from sos_mj.sim import mud, rosbot, sysid_fit
from sos_mj.sim.world import WHEELS

log = logging.getLogger(__name__)

# sos_mj's; a pose source that sees the ground (SLAM, visual odometry, motion capture) on
# /odom; then a ROSbot 2R's own under Husarion's rosbot_ros (ROS 2): the EKF's, the drive
# controller's (both from the wheels, which slip on mud)
ODOM_TOPICS = ("/ugv/odom", "/odom", "/odometry/filtered", "/rosbot_base_controller/odom")
CMD_TOPICS = ("/ugv/cmd_vel", "/cmd_vel")
_SCALES = np.array([0.02, 0.02, 0.05, 0.2])  # m, m, m/s, rad/s: residual units


class CalibrationError(ValueError):
    """A bag or scenario that cannot be calibrated; one line for the user."""


@dataclasses.dataclass(frozen=True)
class CalibrationSettings:
    window: float = 1.0  # s, multiple-shooting window
    settle: float = 0.2  # s at each window's start left out of the residual
    min_speed: float = 0.05  # m/s, commanded speed (or 0.1 × rad/s yaw rate) of a window
    ct_start: float = 0.5  # every patch's C_t at the start: the log alone decides
    ct_bounds: tuple[float, float] = (mud.CT_MIN, 1.0)
    max_iters: int = 30
    xtol: float = 1e-6
    fit_drive: bool = True  # fit the drive's speed and yaw response where the log allows
    speed_bounds: tuple[float, float] = (0.5, 1.5)  # share of the commanded wheel speed
    friction_bounds: tuple[float, float] = (0.2, 1.5)  # floor sliding friction μ

    def __post_init__(self) -> None:
        if not 0 <= self.settle < self.window:
            raise ValueError("need 0 <= settle < window")


@dataclasses.dataclass(frozen=True)
class Log:
    """Odometry rows in the scenario's frame and the commands of a bag."""

    t: np.ndarray  # (n,) s
    xy: np.ndarray  # (n, 2) m
    yaw: np.ndarray  # (n,) rad
    twist: np.ndarray  # (n, 3) forward m/s, lateral m/s, yaw rate rad/s (base frame)
    cmd_t: np.ndarray  # (m,) s
    cmd: np.ndarray  # (m, 2) v m/s, ω rad/s, each in force from its time on


@dataclasses.dataclass(frozen=True)
class PatchFit:
    name: str
    value: float
    low: float
    high: float
    windows: int


@dataclasses.dataclass(frozen=True)
class Calibration:
    """What :func:`calibrate` found; ``name`` and ``run`` as :func:`sysid_fit.write_report`
    expects them. ``drive``: the speed_response and floor_friction fits (PatchFit named
    so), empty where the log holds no window on plain floor."""

    name: str
    patches: tuple[PatchFit, ...]
    unobserved: tuple[str, ...]
    rms_residual: float
    seconds: float
    run: sysid_fit.SysidRun | None = dataclasses.field(repr=False, compare=False)
    drive: tuple[PatchFit, ...] = ()

    def to_json_dict(self, bag, scenario_path) -> dict:
        return {
            "ct": {
                p.name: {
                    "value": round(p.value, 5),
                    "low": round(p.low, 5),
                    "high": round(p.high, 5),
                    "windows": p.windows,
                }
                for p in self.patches
            },
            "unobserved": list(self.unobserved),
            "drive": {
                p.name: {
                    "value": round(p.value, 5),
                    "low": round(p.low, 5),
                    "high": round(p.high, 5),
                    "windows": p.windows,
                }
                for p in self.drive
            },
            "bag": str(bag),
            "scenario": str(scenario_path),
            "rms_residual": round(self.rms_residual, 5),
            "seconds": round(self.seconds, 2),
            **provenance.stamp(),
        }


# ----------------------------------------------------------------------------- reading


def read_log(bag: str | Path, scen: Scenario) -> Log:
    """The odometry and the commands of ``bag``; CalibrationError if it lacks either."""
    try:
        types = topic_types(bag)
    except Exception as err:  # mcap raises its own errors for a file that is no MCAP
        raise CalibrationError(f"{bag}: not a readable MCAP bag ({err})") from None
    odom_topic = next((t for t in ODOM_TOPICS if types.get(t) == "nav_msgs/msg/Odometry"), None)
    cmd_topic = next((t for t in CMD_TOPICS if types.get(t) == "geometry_msgs/msg/Twist"), None)
    if odom_topic is None or cmd_topic is None:
        raise CalibrationError(
            f"{bag}: needs nav_msgs/Odometry on {' or '.join(ODOM_TOPICS)} and "
            f"geometry_msgs/Twist on {' or '.join(CMD_TOPICS)}"
        )
    rows, cmds, frame = [], [], None
    for topic, t, m in read_bag(bag, [odom_topic, cmd_topic]):
        if topic == odom_topic:
            p, q, tw = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist
            stamp = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
            yaw = float(rosbot.yaw_of([q.w, q.x, q.y, q.z]))
            rows.append((stamp, p.x, p.y, yaw, tw.linear.x, tw.linear.y, tw.angular.z))
            frame = m.header.frame_id
        else:
            cmds.append((t, m.linear.x, m.angular.z))
    if len(rows) < 2 or not cmds:
        raise CalibrationError(f"{bag}: too few odometry or command messages")
    odom = np.array(sorted(rows))
    xy, yaw = odom[:, 1:3], odom[:, 3]
    if frame != "map":  # a robot's own odom frame starts where the robot does
        sx, sy, syaw = scen.info.start
        c, s = np.cos(syaw), np.sin(syaw)
        xy = np.column_stack([sx + c * xy[:, 0] - s * xy[:, 1], sy + s * xy[:, 0] + c * xy[:, 1]])
        yaw = yaw + syaw
    cmd = np.array(sorted(cmds))
    return Log(odom[:, 0], xy, yaw, odom[:, 4:7], cmd[:, 0], cmd[:, 1:3])


def _command_at(log: Log, t: np.ndarray) -> np.ndarray:
    """The command in force at times ``t`` (zero before the first)."""
    i = np.searchsorted(log.cmd_t, np.asarray(t) + 1e-9, side="right") - 1
    out = np.where((i >= 0)[..., None], log.cmd[np.clip(i, 0, None)], 0.0)
    return out


def _corners(xy: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """The robot's footprint corners (n, 4, 2) at poses (n,)."""
    hx, hy = rosbot.FOOTPRINT_HALF
    local = np.array([[hx, hy], [hx, -hy], [-hx, hy], [-hx, -hy]])
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    return np.stack(
        [
            xy[:, None, 0] + c * local[:, 0] - s * local[:, 1],
            xy[:, None, 1] + s * local[:, 0] + c * local[:, 1],
        ],
        axis=-1,
    )


FLOOR = ""  # the key of the windows spent wholly on plain floor


def windows(log: Log, scen: Scenario, settings: CalibrationSettings) -> dict[str, list]:
    """mud geom name → the windows (index slices of the log) spent wholly on that patch,
    and :data:`FLOOR` → those spent wholly off every patch and pool."""
    dt = float(np.median(np.diff(log.t)))
    per = int(round(settings.window / dt))
    corners = _corners(log.xy, log.yaw)
    out: dict[str, list] = {p.footprint.name: [] for p in scen.info.mud}
    out[FLOOR] = []
    for start in range(0, len(log.t) - per, per):
        w = slice(start, start + per + 1)
        if not np.allclose(np.diff(log.t[w]), dt, rtol=0.05):
            continue  # a gap in the log
        cmd = _command_at(log, log.t[w])
        if not (np.abs(cmd[:, 0]) + 0.1 * np.abs(cmd[:, 1]) >= settings.min_speed).all():
            continue
        points = corners[w].reshape(-1, 2)
        for patch in scen.info.mud:
            if patch.footprint.contains(points).all():
                out[patch.footprint.name].append(w)
        ground = [p.footprint for p in scen.info.mud] + list(scen.info.water)
        if not any(g.contains(points).any() for g in ground):
            out[FLOOR].append(w)
    return out


# ----------------------------------------------------------------------------- model


def _rest_offset(model: mujoco.MjModel) -> float:
    """Height (m) of the base above the floor once the robot has settled at rest."""
    data = mujoco.MjData(model)
    z0 = float(data.qpos[2])
    mujoco.mj_step(model, data, nstep=int(round(1.0 / model.opt.timestep)))
    return float(data.qpos[2]) - z0


def _initial_state(model, log: Log, i: int, z: float) -> np.ndarray:
    """The world's state at log row ``i``: logged planar pose and twist, resting height."""
    qpos = model.qpos0.copy()
    qvel = np.zeros(model.nv)
    yaw = log.yaw[i]
    qpos[:3] = log.xy[i, 0], log.xy[i, 1], z
    qpos[3:7] = np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)
    v, lat, w = log.twist[i]
    c, s = np.cos(yaw), np.sin(yaw)
    qvel[:3] = c * v - s * lat, s * v + c * lat, 0.0  # free joint: world-frame velocity
    qvel[5] = w  # body-frame angular velocity
    qvel[6:10] = rosbot.wheel_targets(*_command_at(log, log.t[i]))
    return sysid.create_initial_state(model, qpos, qvel, np.zeros(model.na))


def _measured(model, log: Log, w: slice, z: float) -> sysid.TimeSeries:
    """The odometry of window ``w`` as the model's sensors would read it, from t = 0."""
    t = log.t[w] - log.t[w][0]
    data = np.zeros((len(t), model.nsensordata))
    adr = {
        n: int(model.sensor_adr[model.sensor(f"rosbot/{n}").id])
        for n in ("pos", "quat", "vel", "gyro")
    }
    yaw = log.yaw[w]
    data[:, adr["pos"]] = log.xy[w, 0]
    data[:, adr["pos"] + 1] = log.xy[w, 1]
    data[:, adr["pos"] + 2] = z
    data[:, adr["quat"]] = np.cos(yaw / 2)
    data[:, adr["quat"] + 3] = np.sin(yaw / 2)
    data[:, adr["vel"]] = log.twist[w, 0]
    data[:, adr["vel"] + 1] = log.twist[w, 1]
    data[:, adr["gyro"] + 2] = log.twist[w, 2]
    return sysid.TimeSeries.from_names(t, data, model)


def _control(model, log: Log, w: slice) -> sysid.TimeSeries:
    """Wheel servo targets at every physics step of window ``w``, from t = 0."""
    dt = model.opt.timestep
    t0, t1 = log.t[w][0], log.t[w][-1]
    times = dt * np.arange(int(round((t1 - t0) / dt)) + 1)
    ctrl = rosbot.wheel_targets(*_command_at(log, t0 + times).T)
    return sysid.TimeSeries.from_control_names(times, ctrl, model)


# ----------------------------------------------------------------------------- fit


def calibrate(
    bag: str | Path, scen: Scenario, settings: CalibrationSettings = CalibrationSettings()
) -> Calibration:
    """Fit every mud patch the log crossed; see the module docstring."""
    log_ = read_log(bag, scen)
    found = windows(log_, scen, settings)
    floor_windows = found.pop(FLOOR)
    if not (settings.fit_drive and _plane_floor(scen)):
        floor_windows = []  # on a heightfield each window would need its own resting height
    drive_names, floor = _drive_evidence(log_, floor_windows)
    observed = [name for name, ws in found.items() if ws]
    unobserved = tuple(name for name, ws in found.items() if not ws)
    if not observed and not floor:
        return Calibration("calibration", (), unobserved, float("nan"), 0.0, None)
    spec = compose.build_world(scen, compose.WorldOptions(with_uav=False))
    model = spec.compile()
    rest = _rest_offset(model) + float(model.qpos0[2])  # base height at rest on the start
    start_ground = compose.start_lift(scen.info, scen.ground)  # the surface it rests on
    # (label, the ground's height under the robot, windows): each patch's slab, then the floor
    grounds = [(name, scen.ground.slabs[name] + 2 * compose.SLAB, found[name]) for name in observed]
    grounds.append(("floor", scen.ground.start, floor))
    pieces, names = [], []
    for label, ground, group in grounds:
        z = rest - start_ground + ground
        for k, w in enumerate(group):
            pieces.append(
                (
                    _initial_state(model, log_, w.start, z),
                    _control(model, log_, w),
                    _measured(model, log_, w, z),
                )
            )
            names.append(f"{label}_window_{k}")
    params = sysid.ParameterDict()
    for name in observed:

        def set_ct(spec: mujoco.MjSpec, p: sysid.Parameter, name=name) -> None:
            mud.style(
                mud.contact_for(float(np.clip(p.value[0], *settings.ct_bounds))), spec.geom(name)
            )

        params.add(
            sysid.Parameter(
                f"ct_{name}",
                nominal=settings.ct_start,
                min_value=settings.ct_bounds[0],
                max_value=settings.ct_bounds[1],
                modifier=set_ct,
            )
        )
    _add_drive_parameters(params, settings, drive_names)
    initial, controls, sensors = (list(x) for x in zip(*pieces, strict=True))
    ms = sysid.ModelSequences(scen.info.name, spec, names, initial, controls, sensors)
    cols = [
        int(model.sensor_adr[model.sensor("rosbot/pos").id]),
        int(model.sensor_adr[model.sensor("rosbot/pos").id]) + 1,
        int(model.sensor_adr[model.sensor("rosbot/vel").id]),
        int(model.sensor_adr[model.sensor("rosbot/gyro").id]) + 2,
    ]
    labels = ("dx", "dy", "vel_x", "gyro_z")

    def modify_residual(params, pred, meas, model, return_pred_all, state=None, **_):
        del params, model, return_pred_all, state
        t0 = meas.times[0]
        keep = meas.times >= t0 + settings.settle - 1e-9
        times = meas.times[keep]
        times = times[times <= pred.times[-1] + 1e-9]
        p = pred.interpolate(times)[:, cols]
        m = meas.interpolate(times)[:, cols]
        start = meas.data[0, cols[:2]]
        p[:, :2] -= start
        m[:, :2] -= start
        return (
            (m - p) / _SCALES,
            sysid_fit._custom_ts(times, p, labels),
            sysid_fit._custom_ts(times, m, labels),
        )

    solution = sysid_fit.optimize(params, ms, modify_residual, settings.max_iters, settings.xtol)
    opt_params, intervals = solution.params, solution.intervals
    fits = []
    for k, name in enumerate(observed):
        value = float(opt_params[f"ct_{name}"].value[0])
        half = float(intervals[k])
        fits.append(PatchFit(name, value, value - half, value + half, len(found[name])))
        log.info("C_t of %s: %.4f ± %.2g (%d windows)", name, value, half, len(found[name]))
    drive = []
    for k, name in enumerate(drive_names, start=len(observed)):
        value, half = float(opt_params[name].value[0]), float(intervals[k])
        drive.append(PatchFit(name, value, value - half, value + half, len(floor)))
        log.info("%s: %.4f ± %.2g (%d floor windows)", name, value, half, len(floor))
    run = sysid_fit.SysidRun([ms], params, opt_params, solution.result, solution.residual_fn)
    return Calibration(
        f"calibration_{scen.info.name}",
        tuple(fits),
        unobserved,
        solution.rms_residual,
        solution.seconds,
        run,
        tuple(drive),
    )


DRIVE_WINDOWS = 6  # floor windows of each kind fitted at most, spread over the log
DRIVE_EVIDENCE = 3  # floor windows a drive parameter needs before it is fitted
TURNING = 0.3  # rad/s, mean commanded |ω| of a window that tells the yaw response
DRIVING = 0.1  # m/s, mean commanded |v| of a window that tells the speed response


def _drive_evidence(log: Log, floor: list) -> tuple[tuple[str, ...], list]:
    """The drive parameters the floor windows can tell, and the windows to fit them on.

    The speed response needs windows driven forward, the floor's friction windows with
    turns (a straight drive barely scrubs, so μ would be a guess with a tight interval).
    """
    cmd = [np.abs(_command_at(log, log.t[w])).mean(axis=0) for w in floor]
    driving = [w for w, c in zip(floor, cmd, strict=True) if c[0] >= DRIVING]
    turning = [w for w, c in zip(floor, cmd, strict=True) if c[1] >= TURNING]
    names, chosen = [], []
    if len(driving) >= DRIVE_EVIDENCE:
        names.append("speed_response")
        chosen += _spread(driving, DRIVE_WINDOWS)
    if len(turning) >= DRIVE_EVIDENCE:
        names.append("floor_friction")
        chosen += [w for w in _spread(turning, DRIVE_WINDOWS) if w not in chosen]
    return tuple(names), sorted(chosen, key=lambda w: w.start)


def _add_drive_parameters(
    params: sysid.ParameterDict, settings: CalibrationSettings, names: tuple[str, ...]
) -> None:
    """The drive's speed response (1 / the wheel servos' gear) and the floor's friction μ."""

    def set_speed(spec: mujoco.MjSpec, p: sysid.Parameter) -> None:
        for w in WHEELS:
            spec.actuator(f"rosbot/wheel_{w}").gear[0] = 1.0 / float(p.value[0])

    def set_friction(spec: mujoco.MjSpec, p: sysid.Parameter) -> None:
        spec.geom("floor").friction[0] = float(p.value[0])

    if "speed_response" in names:
        lo, hi = settings.speed_bounds
        params.add(sysid.Parameter("speed_response", 1.0, lo, hi, modifier=set_speed))
    if "floor_friction" in names:
        lo, hi = settings.friction_bounds
        nominal = mud.FLOOR.friction[0]
        params.add(sysid.Parameter("floor_friction", nominal, lo, hi, modifier=set_friction))


def _spread(items: list, most: int) -> list:
    """At most ``most`` of ``items``, evenly spread over them, in order."""
    if len(items) <= most:
        return list(items)
    return [items[int(k)] for k in np.linspace(0, len(items) - 1, most).round()]


def _plane_floor(scen: Scenario) -> bool:
    return scen.spec().geom("floor").type == mujoco.mjtGeom.mjGEOM_PLANE


# ----------------------------------------------------------------------------- outputs


def calibrated_scenario(scen: Scenario, values: dict[str, float]) -> str:
    """The scenario's XML with ``ct_<name>`` numerics set to ``values`` (comments kept)."""
    parser = ET.XMLParser(target=ET.TreeBuilder(insert_comments=True))
    root = ET.fromstring(scen.xml, parser=parser)
    custom = root.find("custom")
    if custom is None:
        custom = ET.Element("custom")
        root.insert(0, custom)
    numerics = {n.get("name"): n for n in custom.findall("numeric")}
    for name, value in values.items():
        node = numerics.get(f"ct_{name}")
        if node is None:
            node = ET.SubElement(custom, "numeric", name=f"ct_{name}")
        node.set("data", f"{value:.4g}")
    return ET.tostring(root, encoding="unicode") + "\n"


def write_calibration(
    bag: str | Path,
    scenario_path: str | Path,
    out_dir: str | Path,
    settings: CalibrationSettings = CalibrationSettings(),
) -> tuple[Calibration, list[Path]]:
    """Calibrate and write calibration.json, the fitted scenario and sysid's report."""
    out = check_output_dir(out_dir, create=True)
    scen = load_scenario(scenario_path)
    cal = calibrate(bag, scen, settings)
    out.mkdir(exist_ok=True)
    written = [
        write_json_atomic(out / "calibration.json", cal.to_json_dict(bag, scenario_path)),
        write_text_atomic(
            out / f"{Path(scenario_path).stem}_calibrated.xml",
            calibrated_scenario(scen, {p.name: p.value for p in cal.patches}),
        ),
    ]
    if cal.run is not None:
        written += sysid_fit.write_report([cal], out / "sysid")
    return cal, written
