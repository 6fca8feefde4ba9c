"""Model calibration with MuJoCo's own system identification (``mujoco.sysid``).

Two parameters of the simulator are fitted to trajectories of the world model itself:

- the mud factor K(C_t) of :mod:`sos_mj.sim.mud` (shoe damping
  b_r = K · b_t · (1/C_t − 1)). The "measurement" for mud of efficiency C_t is the
  world's own floor run at 0.5 m/s with its velocity scaled by C_t, the paper's
  definition (speed on mud = C_t × speed on the floor); sysid fits K so that the ROSbot
  on :func:`mud.calibration_scene` mud runs that trajectory. This replaces the root
  finding of :func:`mud.calibrate` by a least-squares fit over the whole steady window,
  with a confidence interval.
- the wheel armature of the particle model (:class:`sos_mj.sim.particles.ParticleParams`):
  the same ROSbot at a 20 ms step, whose wheel rotors are made heavier so that the coarse
  step tracks the 2 ms world. The measurement is a 2 ms world run under a random,
  rate-limited (v, ω) command sequence; sysid fits the armature of the 20 ms model so
  that its pose, velocity and yaw-rate sensors follow that run.

Both fits go through sysid's own pipeline: :class:`mujoco.sysid.Parameter` with an
MjSpec modifier (the geom's ``solref`` and the joints' ``armature`` are plain spec
attributes, so sysid expresses both directly), :class:`mujoco.sysid.ModelSequences`,
:func:`mujoco.sysid.build_residual_fn`, :func:`mujoco.sysid.optimize` and
:func:`mujoco.sysid.calculate_intervals`; :func:`write_report` keeps sysid's
``save_results`` files and its HTML ``default_report``.

One sysid hook is used, ``modify_residual`` (sysid's ``ModifyResidualFn``), to choose
which sensor components enter the residual and in what units: the default residual
takes every component of a sensor and divides it by the norm of its measured column,
which is ~0 for the components a planar robot keeps at zero (vel z, gyro x/y), and the
mud fit compares distance travelled over the steady window (the floor's start-up
transient scaled by C_t is not the mud's transient, so absolute position and the first
seconds carry no information about C_t).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import logging
import pathlib
import time
from collections.abc import Callable, Sequence

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout
from mujoco import sysid

from sos_mj.sim import mud, rosbot

log = logging.getLogger(__name__)

WHEEL_JOINTS = ("wheel_fl_joint", "wheel_fr_joint", "wheel_rl_joint", "wheel_rr_joint")
START_X = mud.CALIBRATION_START_X  # m


# ----------------------------------------------------------------------------- settings


@dataclasses.dataclass(frozen=True)
class MudFitSettings:
    """The straight-line run behind the mud factor K (as :func:`mud.measure_ratio`)."""

    speed: float = 0.5  # m/s, commanded straight-line speed
    settle: float = 3.0  # s, start-up left out of the residual
    measure: float = 4.0  # s, steady window compared after the settle
    k_start: float = 0.35  # initial K (dimensionless)
    k_bounds: tuple[float, float] = (0.2, 0.6)
    max_iters: int = 50
    xtol: float = 1e-6  # relative step at which mujoco.minimize stops


@dataclasses.dataclass(frozen=True)
class ArmatureFitSettings:
    """The random-command run behind the particle model's wheel armature."""

    duration: float = 10.0  # s
    period: float = 0.1  # s, the command changes (and is rate limited) every period
    seed: int = 7  # np.random.default_rng seed of the command sequence
    v_range: tuple[float, float] = (-0.3, 0.8)  # m/s, uniform draw of the v target
    omega_range: tuple[float, float] = (-1.5, 1.5)  # rad/s, uniform draw of the ω target
    world_timestep: float = 0.002  # s, the world model's step (the measurement)
    timestep: float = 0.02  # s, the particle model's step (the model being fitted)
    armature_start: float = 0.004  # kg m², initial armature of each wheel joint
    armature_bounds: tuple[float, float] = (0.001, 0.03)  # kg m²
    chunk: float | None = 1.0  # s, multiple-shooting window (None: one open-loop run)
    max_iters: int = 50
    xtol: float = 1e-6  # relative step at which mujoco.minimize stops


# ----------------------------------------------------------------------------- results


@dataclasses.dataclass(frozen=True)
class SysidRun:
    """What sysid needs again to save and report a fit (see :func:`write_report`)."""

    models_sequences: list
    initial_params: sysid.ParameterDict
    opt_params: sysid.ParameterDict
    opt_result: object  # scipy.optimize.OptimizeResult
    residual_fn: Callable


@dataclasses.dataclass(frozen=True)
class Fit:
    """One fitted scalar parameter.

    ``interval`` is sysid's 95 % confidence half-width (same unit as ``value``), from the
    Jacobian at the optimum and the residual's own spread; ``rms_residual`` is the RMS
    of the (dimensionless, see each fit) residual vector at the optimum.
    """

    name: str
    parameter: str
    value: float
    interval: float
    initial: float
    rms_residual: float
    seconds: float  # wall time of the optimisation, s
    run: SysidRun = dataclasses.field(repr=False, compare=False)


# ----------------------------------------------------------------------------- models


def _one_parameter(name: str, start: float, bounds, modifier) -> sysid.ParameterDict:
    """A sysid parameter set of one scalar, written into the spec by ``modifier``."""
    params = sysid.ParameterDict()
    params.add(
        sysid.Parameter(
            name, nominal=start, min_value=bounds[0], max_value=bounds[1], modifier=modifier
        )
    )
    return params


def _rest_state(model: mujoco.MjModel) -> np.ndarray:
    data = mujoco.MjData(model)
    return sysid.create_initial_state(model, data.qpos, data.qvel, data.act)


def _record(model: mujoco.MjModel, ctrl: np.ndarray):
    """Roll ``model`` from rest under ``ctrl`` (n+1, nu) per step: (control, sensor) series.

    The control series has times k·dt (k = 0…n), the sensor series the times (k+1)·dt of
    the sensor values after each of the n steps (sysid's convention).
    """
    dt = model.opt.timestep
    initial = _rest_state(model)
    state, sensor = mj_rollout.rollout(model, mujoco.MjData(model), initial, ctrl[:-1])
    state, sensor = np.squeeze(state, 0), np.squeeze(sensor, 0)
    control = sysid.TimeSeries.from_control_names(np.arange(len(ctrl)) * dt, ctrl, model)
    sensors = sysid.TimeSeries.from_names(state[:, 0], sensor, model)
    return control, sensors, np.vstack([initial, state])


def _columns(model: mujoco.MjModel, picks: Sequence[tuple[str, int]]) -> list[int]:
    return [int(model.sensor_adr[model.sensor(name).id]) + i for name, i in picks]


def _custom_ts(times: np.ndarray, data: np.ndarray, names: Sequence[str]) -> sysid.TimeSeries:
    mapping = {n: (sysid.SignalType.CustomObs, np.array([i])) for i, n in enumerate(names)}
    return sysid.TimeSeries(times, data, mapping)


@dataclasses.dataclass(frozen=True)
class Solution:
    """What :func:`optimize` found: the fitted parameters, sysid's result, the residual
    function, the residuals at the fit, each parameter's 95 % interval half width (in the
    ParameterDict's order) and the wall time."""

    params: sysid.ParameterDict
    result: object
    residual_fn: Callable
    residuals: list
    intervals: np.ndarray
    seconds: float

    @property
    def rms_residual(self) -> float:
        r = np.concatenate([np.ravel(x) for x in self.residuals])
        return float(np.sqrt(np.mean(r**2)))


def optimize(params, ms, modify_residual, max_iters: int, xtol: float) -> Solution:
    """``mujoco.sysid``'s fit of ``params`` over the model sequences ``ms`` (one thread),
    with mujoco.minimize's iteration printout sent to the debug log, not stdout."""
    residual_fn = sysid.build_residual_fn(
        models_sequences=[ms], modify_residual=modify_residual, n_threads=1
    )
    start = time.perf_counter()
    trace = io.StringIO()  # mujoco.minimize prints its iterations even when not verbose
    with contextlib.redirect_stdout(trace):
        opt_params, result = sysid.optimize(
            initial_params=params,
            residual_fn=residual_fn,
            optimizer="mujoco",
            verbose=False,
            max_iters=max_iters,
            xtol=xtol,
            mu_factor=10.0,  # coarser regulariser steps: fewer rollouts once converged
        )
    log.debug("%s", trace.getvalue())
    seconds = time.perf_counter() - start
    residuals, _, _ = residual_fn(opt_params.as_vector(), opt_params)
    _, intervals = sysid.calculate_intervals(residuals, result.jac)
    return Solution(opt_params, result, residual_fn, residuals, np.asarray(intervals), seconds)


def _optimize(name, label, params, ms, modify_residual, settings) -> Fit:
    solution = optimize(params, ms, modify_residual, settings.max_iters, settings.xtol)
    opt_params, result, residual_fn = solution.params, solution.result, solution.residual_fn
    seconds, intervals = solution.seconds, solution.intervals
    fit = Fit(
        name=name,
        parameter=label,
        value=float(opt_params[label].value[0]),
        interval=float(intervals[0]),
        initial=float(params[label].value[0]),
        rms_residual=solution.rms_residual,
        seconds=seconds,
        run=SysidRun([ms], params, opt_params, result, residual_fn),
    )
    log.info(
        "sysid %s: %s = %.6g ± %.2g (RMS residual %.3g, %.1f s)",
        name,
        label,
        fit.value,
        fit.interval,
        fit.rms_residual,
        seconds,
    )
    return fit


# ----------------------------------------------------------------------------- mud factor


def mud_reference(ct: float, timestep: float = 0.002, settings: MudFitSettings = MudFitSettings()):
    """The measurement for mud of efficiency ``ct``: the floor run with its speed × C_t.

    Returns (control, sensors) TimeSeries: the floor scene's wheel targets for a straight
    run at ``settings.speed`` and its sensors, with ``vel`` scaled by C_t and the ``pos``
    x progress (from the start) scaled by C_t. Other sensor components are the floor's and
    are not used by :func:`fit_mud_factor`.
    """
    floor = mud.calibration_scene(None, timestep)
    n = int(round((settings.settle + settings.measure) / timestep))
    ctrl = np.tile(rosbot.wheel_targets(settings.speed, 0.0), (n + 1, 1))
    control, sensors, _ = _record(floor, ctrl)
    data = sensors.data.copy()
    vel = _columns(floor, [("vel", i) for i in range(3)])
    (px,) = _columns(floor, [("pos", 0)])
    data[:, vel] *= ct
    data[:, px] = START_X + ct * (data[:, px] - START_X)
    return control, sysid.TimeSeries(sensors.times, data, sensors.signal_mapping)


def fit_mud_factor(
    ct: float, timestep: float = 0.002, settings: MudFitSettings = MudFitSettings()
) -> Fit:
    """Fit K(C_t) with sysid so that the robot on mud runs at C_t × its floor speed.

    The model is :func:`mud.calibration_scene` with shoe damping ``mud.analytic_damping(ct, K)``
    (through :func:`mud.calibration_spec` and a sysid Parameter whose modifier writes the mud
    geom's ``solref``). The residual, over the steady window [settle, settle + measure]
    (s), stacks the forward velocity error divided by C_t·speed and the distance-travelled
    error (from the window's start) divided by C_t·speed·measure: both dimensionless.
    ``Fit.value`` is K (dimensionless), comparable with :data:`mud.CALIBRATION`.
    """
    mud._check_ct(ct)
    if ct >= 1.0:
        raise ValueError("C_t = 1 is the floor: no mud to fit")
    control, measured = mud_reference(ct, timestep, settings)
    spec = mud.calibration_spec(mud.analytic_damping(ct, settings.k_start), timestep)
    model = spec.compile()
    vx, px = _columns(model, [("vel", 0), ("pos", 0)])
    v_scale = ct * settings.speed
    x_scale = v_scale * settings.measure
    t0 = settings.settle

    def modify_residual(params, pred, meas, model, return_pred_all, state=None, **_):
        del params, model, return_pred_all, state
        keep = pred.times >= t0 - 1e-9
        times = pred.times[keep]
        m = meas.interpolate(times)
        p = pred.data[keep]
        prog_p, prog_m = p[:, px] - p[0, px], m[:, px] - m[0, px]
        res = np.column_stack([(m[:, vx] - p[:, vx]) / v_scale, (prog_m - prog_p) / x_scale])
        names = ("vel_x", "progress_x")
        return (
            res,
            _custom_ts(times, np.column_stack([p[:, vx], prog_p]), names),
            _custom_ts(times, np.column_stack([m[:, vx], prog_m]), names),
        )

    def set_k(spec: mujoco.MjSpec, p: sysid.Parameter) -> None:
        spec.geom("mud_calibration").solref = [
            -mud.MUD_STIFFNESS,
            -mud.analytic_damping(ct, p.value[0]),
        ]

    params = _one_parameter("K", settings.k_start, settings.k_bounds, set_k)
    ms = sysid.ModelSequences(
        f"mud_ct_{ct:g}",
        spec,
        f"straight_{settings.speed:g}_mps",
        _rest_state(model),
        control,
        measured,
    )
    return _optimize(f"mud_ct_{ct:g}", "K", params, ms, modify_residual, settings)


# ----------------------------------------------------------------------------- armature


def command_sequence(settings: ArmatureFitSettings = ArmatureFitSettings()) -> np.ndarray:
    """Piecewise-constant (v, ω) commands (n_periods, 2), m/s and rad/s, rate limited.

    A new target is drawn uniformly every ``settings.period`` from a fixed seed and
    passed through :func:`rosbot.limit_command`, as the UGV's controller would.
    """
    rng = np.random.default_rng(settings.seed)
    n = int(round(settings.duration / settings.period))
    v, w = 0.0, 0.0
    out = np.empty((n, 2))
    for i in range(n):
        v_t = rng.uniform(*settings.v_range)
        w_t = rng.uniform(*settings.omega_range)
        v, w = rosbot.limit_command(v_t, w_t, v, w, settings.period)
        out[i] = float(v), float(w)
    return out


def armature_reference(settings: ArmatureFitSettings = ArmatureFitSettings()):
    """The world run (floor scene, world step) under :func:`command_sequence`.

    Returns (control, sensors, states): control and sensor TimeSeries and the world's
    full physics state at every step time k·dt (k = 0…n), initial state included.
    """
    world = mud.calibration_scene(None, settings.world_timestep)
    per = int(round(settings.period / settings.world_timestep))
    targets = rosbot.wheel_targets(*command_sequence(settings).T)
    ctrl = np.repeat(targets, per, axis=0)
    ctrl = np.vstack([ctrl, ctrl[-1:]])  # the n+1-th sample closes the series
    return _record(world, ctrl)


def _chunks(control, sensors, states, world_dt: float, chunk: float | None):
    """Split the world run into windows of ``chunk`` s (multiple shooting), or keep it whole.

    Each window starts from the world's own state at its start time, so the fit compares
    how the coarse model evolves over ``chunk`` seconds, not how far an open-loop 10 s
    run drifts (which is chaotic in the armature: a skid-steer's heading error grows).
    """
    n = len(sensors.times)
    per = n if chunk is None else int(round(chunk / world_dt))
    out = []
    for start in range(0, n - per + 1, per):
        window = slice(start, start + per + 1)
        out.append(
            (
                states[start],
                sysid.TimeSeries(
                    control.times[window], control.data[window], control.signal_mapping
                ),
                sysid.TimeSeries(
                    sensors.times[start : start + per],
                    sensors.data[start : start + per],
                    sensors.signal_mapping,
                ),
            )
        )
    return out


def armature_spec(armature: float, timestep: float) -> mujoco.MjSpec:
    """The floor scene at ``timestep`` with every wheel joint's armature (kg m²) set."""
    spec = mud.calibration_spec(None, timestep)
    for j in WHEEL_JOINTS:
        spec.joint(j).armature = armature
    return spec


def armature_drift(armature: float, settings: ArmatureFitSettings = ArmatureFitSettings()):
    """Planar distance (m) between the coarse model and the world over the whole run.

    Open loop from rest under :func:`command_sequence`, the coarse model with wheel
    ``armature`` (kg m²); returns (times (s), distance (m)) at the coarse step times.
    """
    control, sensors, _ = armature_reference(settings)
    model = armature_spec(armature, settings.timestep).compile()
    ctrl = control.resample(target_dt=settings.timestep).data[:-1]
    state, sensor = mj_rollout.rollout(model, mujoco.MjData(model), _rest_state(model), ctrl)
    times = state[0][:, 0]
    cols = _columns(model, [("pos", 0), ("pos", 1)])
    diff = sensor[0][:, cols] - sensors.interpolate(times)[:, cols]
    return times, np.linalg.norm(diff, axis=1)


def closed_loop_drift(
    armature: float, settings: ArmatureFitSettings = ArmatureFitSettings(), seconds: float = 10.0
) -> np.ndarray:
    """Planar distance (m) per control period between the coarse model and the world.

    Both run the same closed loop on their own pose (a weaving drive towards a point 7 m
    ahead, 0.6 m/s, ω = clip(2·heading error ± 0.6, ±1.5) rad/s, rate limited every
    ``settings.period``), as the particles do against the world; the coarse model at
    ``settings.timestep`` with wheel ``armature`` (kg m²), the world at its own step.
    """
    goal = np.array([START_X + 7.0, 0.0])
    runs = []
    for model in (
        mud.calibration_scene(None, settings.world_timestep),
        armature_spec(armature, settings.timestep).compile(),
    ):
        data = mujoco.MjData(model)
        nstep = int(round(settings.period / model.opt.timestep))
        v = w = 0.0
        xy = []
        for _ in range(int(round(seconds / settings.period))):
            x, y = data.qpos[:2]
            yaw = float(rosbot.yaw_of(data.qpos[3:7]))
            err = np.angle(np.exp(1j * (np.arctan2(goal[1] - y, goal[0] - x) - yaw)))
            w_t = np.clip(2.0 * err + 0.6 * np.sign(np.sin(2.0 * x)), -1.5, 1.5)
            v, w = (float(c) for c in rosbot.limit_command(0.6, w_t, v, w, settings.period))
            data.ctrl[:] = rosbot.wheel_targets(v, w)
            mujoco.mj_step(model, data, nstep=nstep)
            xy.append(data.qpos[:2].copy())
        runs.append(np.array(xy))
    return np.linalg.norm(runs[1] - runs[0], axis=1)


def fit_particle_armature(settings: ArmatureFitSettings = ArmatureFitSettings()) -> Fit:
    """Fit the wheel armature (kg m²) of the coarse-step ROSbot to the world run.

    One sysid Parameter, applied to the four wheel joints by a spec modifier. The world
    run is cut into ``settings.chunk`` s windows, each a sysid sequence starting from
    the world's state (multiple shooting). The residual compares, at the coarse model's
    step times, planar position x and y (divided by 0.05 m, the particles' tolerance),
    forward velocity (by 0.1 m/s) and yaw rate (by 0.3 rad/s): the components a planar
    robot actually moves in.
    """
    control, measured, states = armature_reference(settings)
    spec = armature_spec(settings.armature_start, settings.timestep)
    model = spec.compile()
    picks = [("pos", 0), ("pos", 1), ("vel", 0), ("gyro", 2)]
    cols = _columns(model, picks)
    scale = np.array([0.05, 0.05, 0.1, 0.3])
    names = ("pos_x", "pos_y", "vel_x", "gyro_z")

    def modify_residual(params, pred, meas, model, return_pred_all, state=None, **_):
        del params, model, return_pred_all, state
        m = meas.interpolate(pred.times)[:, cols]
        p = pred.data[:, cols]
        return (
            (m - p) / scale,
            _custom_ts(pred.times, p, names),
            _custom_ts(pred.times, m, names),
        )

    def set_armature(spec: mujoco.MjSpec, p: sysid.Parameter) -> None:
        for j in WHEEL_JOINTS:
            spec.joint(j).armature = float(p.value[0])

    params = _one_parameter(
        "wheel_armature", settings.armature_start, settings.armature_bounds, set_armature
    )
    pieces = _chunks(control, measured, states, settings.world_timestep, settings.chunk)
    initial, controls, sensors = (list(x) for x in zip(*pieces, strict=True))
    ms = sysid.ModelSequences(
        f"particles_{settings.timestep * 1000:g}ms",
        spec,
        [f"seed_{settings.seed}_window_{i}" for i in range(len(pieces))],
        initial,
        controls,
        sensors,
    )
    return _optimize("particle_armature", "wheel_armature", params, ms, modify_residual, settings)


# ----------------------------------------------------------------------------- report


def write_report(fits: Sequence[Fit], out_dir) -> list[pathlib.Path]:
    """Keep sysid's own record of each fit under ``out_dir/<fit name>/``.

    ``mujoco.sysid.save_results`` writes params_x_0.yaml, params_x_hat.yaml,
    results.pkl, confidence.pkl and the identified model's XML; ``default_report``
    writes report.html (parameters, signals, intervals, covariance, optimisation
    trace; no videos, which would need an OpenGL context). Returns the report paths.
    """
    out = pathlib.Path(out_dir)
    reports = []
    for fit in fits:
        run = fit.run
        folder = out / fit.name
        sysid.save_results(
            experiment_results_folder=folder,
            models_sequences=run.models_sequences,
            initial_params=run.initial_params,
            opt_params=run.opt_params,
            opt_result=run.opt_result,
            residual_fn=run.residual_fn,
        )
        sysid.default_report(
            models_sequences=run.models_sequences,
            initial_params=run.initial_params,
            opt_params=run.opt_params,
            residual_fn=run.residual_fn,
            opt_result=run.opt_result,
            title=f"sos_mj sysid: {fit.name}",
            save_path=folder,
            generate_videos=False,
        )
        reports.append(folder / "report.html")
        log.info("sysid report for %s in %s", fit.name, folder)
    return reports


def main(out_dir="sysid_report", cts=(0.1, 0.3, 0.5, 0.7, 0.9)) -> list[Fit]:
    """Fit K at ``cts`` and the particle armature, and keep sysid's reports in ``out_dir``."""
    fits = [fit_mud_factor(ct) for ct in cts] + [fit_particle_armature()]
    write_report(fits, out_dir)
    return fits


if __name__ == "__main__":
    import sys

    logging.basicConfig(level=logging.INFO)
    main(*sys.argv[1:2])
