"""Time the sensors and the map updates they feed, all in one run.

    python benchmarks/sensing.py [SCENARIO] [--repeat N]

Prints the time per LiDAR scan (single and batched), per camera frame with the
rendered and the ray-cast backend and their ratio, and per map update
(``integrate_scan``, ``integrate_classes``). The UAV hovers at the camera's
working altitude over the middle of the arena, the UGV stands at the start.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from sos_mj.gl import choose_backend  # noqa: E402

choose_backend()

import mujoco  # noqa: E402
from mujoco import batch as mjbatch  # noqa: E402

from sos_mj.mapping.grid import OccupancyMap  # noqa: E402
from sos_mj.mapping.truth import grid_spec_for  # noqa: E402
from sos_mj.scenario.compose import WorldOptions, compile_world  # noqa: E402
from sos_mj.scenario.load import load_scenario  # noqa: E402
from sos_mj.sensing.camera import CameraParams, DownCamera, RenderUnavailable  # noqa: E402
from sos_mj.sensing.lidar import BatchLidar, Lidar, LidarParams  # noqa: E402
from sos_mj.sim import paths  # noqa: E402

BATCH = 64  # simulations in the batched LiDAR timing


def per_call(fn, repeat: int) -> float:
    """Median seconds per call of fn() over ``repeat`` calls, after one warm-up call."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(paths.SCENARIOS / "fig1_blocked.xml"))
    parser.add_argument("--repeat", type=int, default=50)
    args = parser.parse_args(argv)

    scen = load_scenario(args.scenario)
    info = scen.info
    model = compile_world(scen)
    data = mujoco.MjData(model)
    cam_params = CameraParams()
    x0, x1, y0, y1 = info.bounds
    uav = model.joint("crazyflie/root").qposadr[0]
    data.qpos[uav : uav + 7] = [0.5 * (x0 + x1), 0.5 * (y0 + y1), cam_params.altitude, 1, 0, 0, 0]
    mujoco.mj_forward(model, data)

    lidar_params = LidarParams()
    lidar = Lidar(model, lidar_params)
    batch_model = compile_world(scen, WorldOptions(with_uav=False))
    sims = mjbatch.Batch(batch_model, nsim=BATCH)
    sims.reset()
    batch_lidar = BatchLidar(batch_model, lidar_params)
    ray_cam = DownCamera(model, info, cam_params, backend="ray")
    try:
        render_cam: DownCamera | None = DownCamera(model, info, cam_params, backend="render")
    except RenderUnavailable as err:
        render_cam = None
        unavailable = str(err)

    spec = grid_spec_for(info)
    grid = OccupancyMap(spec)
    scan = lidar.scan(data)
    view = ray_cam.capture(data)

    def integrate_scan():
        max_range = lidar_params.max_range
        grid.integrate_scan(scan.origin[:2], scan.angles, scan.ranges, scan.hit, max_range)

    def integrate_classes():
        grid.integrate_classes(view.points, view.classes, view.ct)

    px = f"{cam_params.pixels}x{cam_params.pixels} px"
    n = args.repeat
    times = {
        f"LiDAR scan ({lidar_params.beams} beams, mj_multiRay)": per_call(
            lambda: lidar.scan(data), n
        ),
        f"LiDAR scans, batch of {BATCH} (Batch.ray, {sims.nthread} threads)": per_call(
            lambda: batch_lidar.scan(sims), max(5, n // 5)
        ),
        f"camera frame, ray backend ({px})": per_call(lambda: ray_cam.capture(data), n),
    }
    render_label = f"camera frame, render backend ({px}, EGL)"
    if render_cam is not None:
        times[render_label] = per_call(lambda: render_cam.capture(data), n)
    times["map update: integrate_scan"] = per_call(integrate_scan, n)
    times[f"map update: integrate_classes ({len(view.points)} samples)"] = per_call(
        integrate_classes, n
    )

    print(f"{info.summary()}; median of {n} calls")
    for label, seconds in times.items():
        print(f"  {label:<60s} {seconds * 1e3:8.3f} ms")
    if render_cam is not None:
        ratio = times[render_label] / times[f"camera frame, ray backend ({px})"]
        print(f"  {'camera frame time, render / ray':<60s} {ratio:8.2f}")
        render_cam.close()
    else:
        print(f"  render backend not timed: {unavailable}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
