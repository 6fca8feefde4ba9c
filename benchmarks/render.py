"""Time a mission video frame at 640×480, with and without the overlays, in one run.

    python benchmarks/render.py [SCENARIO] [--repeat N] [--size WxH]

Prints ms per frame (median) of the overview camera: the bare scene, the scene
with a full overlay (200 particles in two clusters, predicted trajectory, A*
and MPPI waypoints, x_r, x_c, half the arena's known map as tiles) and the
caption, the overlay's extra cost, and one frame of the whole recorder path
(both views side by side). Target: ≤ 10 ms per 640×480 frame with overlays.
The GL renderer is named, since a software one (llvmpipe) is far slower than a GPU.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from sos_mj.gl import choose_backend  # noqa: E402

choose_backend()

import numpy as np  # noqa: E402

from sos_mj.mapping.truth import grid_spec_for, terrain_truth  # noqa: E402
from sos_mj.mission.video_frame import OverlayFrame  # noqa: E402
from sos_mj.render.overlay import UgvView  # noqa: E402
from sos_mj.render.recorder import FrameRenderer, VideoOptions  # noqa: E402
from sos_mj.render.video import RenderUnavailable  # noqa: E402
from sos_mj.sim import paths  # noqa: E402
from sos_mj.sim.world import World  # noqa: E402

TARGET_MS = 10.0


def per_call(fn, repeat: int) -> float:
    """Median seconds per call of fn() over ``repeat`` calls, after two warm-up calls."""
    fn()
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def busy_overlay(world: World) -> tuple[UgvView, OverlayFrame]:
    """Every overlay item at a realistic count; the west half of the true map known."""
    info = world.info
    spec = grid_spec_for(info, 0.1)
    known = terrain_truth(info, spec)[0].astype(np.int8)
    known[:, spec.shape[1] // 2 :] = -1
    rng = np.random.default_rng(0)
    (x0, x1, y0, y1), (gx, gy) = info.bounds, info.goal
    centre = np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1)])
    particles = np.concatenate(
        [rng.normal(centre + [0, 1], 0.4, (100, 2)), rng.normal(centre - [0, 1], 0.4, (100, 2))]
    )
    s = np.linspace(0, 1, 60)[:, None]
    start = np.asarray(info.start[:2])
    predicted = start + s * (np.array([gx, gy]) - start) + np.sin(6 * s) * [0, 0.5]
    waypoints = predicted[::12]
    frame = OverlayFrame(
        predicted=predicted,
        particles=particles,
        clusters=np.repeat([0, 1], 100),
        astar=waypoints,
        mppi=waypoints + 0.1,
        rendezvous=predicted[10],
        checkpoint=predicted[30],
        uav_state="explore",
        known_map=known,
        map_spec=spec,
    )
    return UgvView(route=predicted[::3], waypoints=waypoints), frame


def gl_renderer() -> str:
    try:
        from OpenGL import GL

        return GL.glGetString(GL.GL_RENDERER).decode()
    except Exception:  # noqa: BLE001 - informational only
        return "unknown"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default=str(paths.SCENARIOS / "fig9_hazard_mud.xml"))
    ap.add_argument("--repeat", type=int, default=60)
    ap.add_argument("--size", default="640x480")
    args = ap.parse_args(argv)
    size = tuple(int(v) for v in args.size.split("x"))
    world = World.from_file(args.scenario, with_uav=True)
    ugv, overlay = busy_overlay(world)
    caption = ["t =  12.3 s  scenario", "UGV: waypoint_tracking, 3 waypoints", "UAV: explore"]
    try:
        bare = FrameRenderer(world.model, VideoOptions(size=size, overlays=False, text=False))
        full = FrameRenderer(world.model, VideoOptions(size=size))
        both = FrameRenderer(world.model, VideoOptions(size=size, view="both"))
    except RenderUnavailable as err:
        print(f"not timed: {err}")
        return 1
    t_bare = per_call(lambda: bare.render(world.data), args.repeat)
    t_full = per_call(lambda: full.render(world.data, ugv, overlay, caption), args.repeat)
    t_both = per_call(lambda: both.render(world.data, ugv, overlay, caption), args.repeat // 2)
    geoms = world.model.ngeom
    print(f"{world.info.summary()}; GL renderer: {gl_renderer()}; median of {args.repeat} frames")
    print(f"  model geoms {geoms}, overlay geoms dropped {full.drawer.dropped}")
    w, h = size
    rows = [
        (f"overview {w}x{h}, bare scene", t_bare),
        (f"overview {w}x{h}, overlays + caption", t_full),
        ("  overlay + caption cost", t_full - t_bare),
        (f"overview + chase {2 * w}x{h}, overlays + caption", t_both),
    ]
    for label, seconds in rows:
        print(f"  {label:<52s} {seconds * 1e3:8.2f} ms")
    verdict = "met" if t_full * 1e3 <= TARGET_MS else "NOT met"
    print(f"  target <= {TARGET_MS:g} ms per frame with overlays: {verdict}")
    for r in (bare, full, both):
        r.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
