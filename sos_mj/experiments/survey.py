"""`sos-mj survey`: the UAV maps a whole arena with its downward camera, scored against the truth.

The UAV climbs at the start to its working altitude, then flies a lawnmower
(boustrophedon) pattern over the arena with lanes along its longer side,
spaced less than the camera footprint's diameter (the footprint on obstacle
tops, which is smaller than on the floor), while its camera captures frames
at a fixed rate. The frames build an :class:`~sos_mj.mapping.grid.OccupancyMap`,
which is finally scored against the scenario's ground truth
(:func:`sos_mj.mapping.compare.compare` over the arena's cells).

Fusion. ``nearest`` (the default) gives each cell the class of the one ground
sample, over all frames, that fell nearest its centre, the class the truth
raster gives it; the map gets one decisive sample per cell. A frame whose
nearest sample to a centre is an occluding edge (``GroundView.edge``) with the
centre behind it, away from the camera, leaves that cell to other frames: the
floor there is hidden. ``frames`` folds
each frame into the map as it comes (``integrate_classes``: the majority of the
frame's samples in a cell, the last frame wins), as a mission does. Near
obstacle outlines that majority is biased: a perspective view samples an
obstacle's top more densely than the floor (it is nearer the camera), and the
floor just behind an obstacle is hidden, so cells that the outline crosses
lean to obstacle on the side away from the camera.

Scoring. The truth gives a cell the class at its centre. Where an outline runs
through cell centres (a 0.3 m wall centred on the 0.1 m lattice has both faces
on centres) that class is decided by floating-point rounding, and no sensor
can match it better than a coin toss. Such *ambiguous* cells, whose class
changes within ``AMBIGUITY`` m of the centre, are left out of the scored
region; the report counts them and also gives the scores over every arena
cell (``all_cells``).
"""

from __future__ import annotations

import dataclasses
import logging
import math
from pathlib import Path
from typing import Literal

import numpy as np

from sos_mj import provenance
from sos_mj.mapping.compare import compare
from sos_mj.mapping.grid import OccupancyMap, Terrain
from sos_mj.mapping.truth import arena_mask, cell_centres, grid_spec_for, rasterise, terrain_truth
from sos_mj.planning.grid import GridSpec
from sos_mj.scenario.load import load_scenario
from sos_mj.sensing.camera import Backend, CameraParams, DownCamera, GroundView
from sos_mj.sim.quadrotor import FlightGains, Setpoint
from sos_mj.sim.world import World

log = logging.getLogger(__name__)

Fusion = Literal["nearest", "frames"]

AMBIGUITY = 1e-3  # m: a cell is ambiguous if its true class changes this close to its centre


@dataclasses.dataclass(frozen=True)
class SurveyParams:
    """How the survey flies.

    camera: the downward camera (its altitude is the flight altitude, its rate
    the frame rate). speed: m/s, how fast the position setpoint moves along the
    pattern (1.4, under the controller's 1.5 m/s limit so the UAV keeps up).
    lane_fill: lane spacing is at most this fraction of the footprint diameter
    (0.85: neighbouring footprints overlap by 15 %). corner_reach: lanes
    end where the arena's corners lie within this fraction of that radius of the path
    (0.9). climb_tolerance: m, how close to the altitude the UAV must be before
    it leaves the start and frames count (0.05). max_time: s of simulated time
    before the survey gives up (600). fusion: ``nearest`` or ``frames`` (module
    docstring). top_height: m, the tallest obstacle top the lanes must see whole
    (0.6, the shipped obstacles): the square image holds a circle of R_a on the
    floor but only R_a·(h - top_height)/h on a top, h the camera's height, so
    lanes are spaced for the latter (2.4 m at the defaults).
    """

    camera: CameraParams = CameraParams()
    speed: float = 1.4
    lane_fill: float = 0.85
    corner_reach: float = 0.9
    climb_tolerance: float = 0.05
    max_time: float = 600.0
    fusion: Fusion = "nearest"
    top_height: float = 0.6

    def __post_init__(self) -> None:
        if not 0 < self.speed <= FlightGains().v_max:
            raise ValueError(f"speed must be in (0, {FlightGains().v_max}] m/s")
        if not 0 < self.lane_fill < 1 or not 0 < self.corner_reach <= 1:
            raise ValueError("need 0 < lane_fill < 1 and 0 < corner_reach <= 1")
        if self.fusion not in ("nearest", "frames"):
            raise ValueError(f"unknown fusion {self.fusion!r}: use 'nearest' or 'frames'")


def lawnmower(
    bounds: tuple[float, float, float, float],
    radius: float,
    start: tuple[float, float],
    lane_fill: float = 0.85,
    corner_reach: float = 0.9,
) -> np.ndarray:
    """Waypoints (m, 2) m of a boustrophedon over ``bounds`` for a footprint of ``radius`` m.

    Lanes run along the arena's longer side, ``n = ceil(depth / (lane_fill·2·radius))``
    of them, evenly spaced with half a spacing to the edges, so every point is
    within ``lane_fill·radius`` of a lane. The pattern starts with the edge
    lane nearer to ``start``, at its end nearer to ``start``. The first waypoint
    is ``start`` itself.
    """
    x0, x1, y0, y1 = bounds
    along_x = (x1 - x0) >= (y1 - y0)
    a0, a1, b0, b1 = (x0, x1, y0, y1) if along_x else (y0, y1, x0, x1)
    sa, sb = start if along_x else start[::-1]
    n = max(1, math.ceil((b1 - b0) / (lane_fill * 2.0 * radius)))
    spacing = (b1 - b0) / n
    lanes = b0 + (np.arange(n) + 0.5) * spacing
    if sb > 0.5 * (b0 + b1):
        lanes = lanes[::-1]
    reach = corner_reach * radius
    inset = min(math.sqrt(max(reach**2 - (0.5 * spacing) ** 2, 0.0)), 0.5 * (a1 - a0))
    ends = [a0 + inset, a1 - inset]
    if abs(sa - ends[1]) < abs(sa - ends[0]):
        ends = ends[::-1]
    points = [(sa, sb)]
    for i, b in enumerate(lanes):
        first, last = ends if i % 2 == 0 else ends[::-1]
        points += [(first, b), (last, b)]
    out = np.array(points, dtype=float)
    # A lane shorter than twice the inset collapses to a point: drop the repeat.
    keep = np.concatenate([[True], np.any(np.diff(out, axis=0) != 0, axis=1)])
    out = out[keep]
    return out if along_x else out[:, ::-1].copy()


class _Carrot:
    """A point moving along a polyline (m, 2) at constant speed: the UAV's position setpoint."""

    def __init__(self, points: np.ndarray) -> None:
        self.points = points
        seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
        self.cum = np.concatenate([[0.0], np.cumsum(seg)])
        self.s = 0.0

    @property
    def length(self) -> float:
        return float(self.cum[-1])

    def advance(self, ds: float) -> np.ndarray:
        self.s = min(self.s + ds, self.length)
        x = np.interp(self.s, self.cum, self.points[:, 0])
        y = np.interp(self.s, self.cum, self.points[:, 1])
        return np.array([x, y])


class _NearestSample:
    """Per cell, the class and C_t of the nearest sample to its centre seen so far."""

    def __init__(self, spec: GridSpec) -> None:
        self.spec = spec
        self.centres = cell_centres(spec).reshape(-1, 2)
        n = self.centres.shape[0]
        self.dist2 = np.full(n, np.inf)  # m², squared distance of the best sample
        self.classes = np.zeros(n, dtype=np.int8)
        self.ct = np.ones(n)

    def add(self, view: GroundView) -> None:
        """Offer a frame's samples to the cells they fall in.

        A centre farther from the nadir than its nearest sample, when that
        sample lies on an occluding edge, may be floor the edge hides: the
        frame does not decide that cell.
        """
        cells = self.spec.world_to_cell(view.points)
        on = self.spec.in_bounds(cells)
        flat = np.ravel_multi_index((cells[on, 0], cells[on, 1]), self.spec.shape)
        points = view.points[on]
        d2 = np.sum((points - self.centres[flat]) ** 2, axis=1)
        order = np.lexsort((d2, flat))  # by cell, nearest first
        cell, first = np.unique(flat[order], return_index=True)
        best = order[first]
        p = points[best]
        beyond = np.einsum("ij,ij->i", self.centres[cell] - p, p - view.nadir) > 0
        hidden = view.edge[on][best] & beyond
        better = (d2[best] < self.dist2[cell]) & ~hidden
        cell, best = cell[better], best[better]
        self.dist2[cell] = d2[best]
        self.classes[cell] = view.classes[on][best]
        self.ct[cell] = view.ct[on][best]

    def write(self, grid: OccupancyMap) -> None:
        """Give every sampled cell of ``grid`` its nearest sample, decisively."""
        flat = np.flatnonzero(np.isfinite(self.dist2))
        cells = np.stack(np.unravel_index(flat, self.spec.shape), axis=-1)
        grid.integrate_classes(cells, self.classes[flat], self.ct[flat])


def ambiguous_cells(info, spec: GridSpec, eps: float = AMBIGUITY) -> np.ndarray:
    """Cells (ny, nx) bool whose true class differs somewhere within ``eps`` m of the centre.

    Probes the centre nudged by ±eps along x, y and both diagonals, with the
    truth's own rasteriser on nudged copies of the grid.
    """
    base, _ = terrain_truth(info, spec)
    out = np.zeros(spec.shape, dtype=bool)
    for dx, dy in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)]:
        origin = (spec.origin[0] + dx * eps, spec.origin[1] + dy * eps)
        nudged, _ = terrain_truth(info, GridSpec(origin=origin, res=spec.res, shape=spec.shape))
        out |= nudged != base
    return out


def run_survey(
    path: str | Path,
    backend: Backend = "render",
    res: float = 0.1,
    params: SurveyParams = SurveyParams(),
) -> tuple[dict, OccupancyMap, OccupancyMap]:
    """Survey the scenario at ``path`` with the UAV's camera; score the map.

    backend: the camera backend, ``render`` (EGL; raises
    :class:`~sos_mj.sensing.camera.RenderUnavailable` without it) or ``ray``.
    res: m, map cell side. Raises :class:`~sos_mj.scenario.format.ScenarioError`
    for an unusable file.

    Returns ``(report, estimate, truth)``: the JSON-ready report
    ``{scenario, backend, fusion, coverage, classes: {free|obstacle|mud|water:
    {precision, recall, support}}, ambiguous_cells, all_cells: {coverage,
    classes}, frames, sim_time}`` (undefined scores are None; ``coverage`` and
    ``classes`` leave out ambiguous cells, ``all_cells`` does not), the map
    built from the frames and the ground-truth map on the same grid.
    """
    scen = load_scenario(path)
    world = World(scen, with_uav=True)
    info = world.info
    spec = grid_spec_for(info, res)
    estimate = OccupancyMap(spec)
    cam_params = params.camera
    altitude = cam_params.altitude
    every = max(1, round(cam_params.period / world.control_period))
    frames = 0
    nearest = _NearestSample(spec) if params.fusion == "nearest" else None
    with DownCamera(world.model, info, cam_params, backend=backend) as camera:
        # Lanes close enough for the image to hold obstacle tops, not just the floor, between them.
        reach = camera.radius_at(params.top_height)
        route = _Carrot(
            lawnmower(info.bounds, reach, info.start[:2], params.lane_fill, params.corner_reach)
        )
        world.command_uav(Setpoint(z=altitude, xy=tuple(route.advance(0.0))))
        climbing, period = True, 0
        while world.time < params.max_time:
            world.step()
            pos = world.uav_position()
            if climbing:
                climbing = abs(pos[2] - altitude) > params.climb_tolerance
                continue
            goal = route.advance(params.speed * world.control_period)
            world.command_uav(Setpoint(z=altitude, xy=(float(goal[0]), float(goal[1]))))
            if period % every == 0:
                view = camera.capture(world.data)
                if nearest is None:
                    estimate.integrate_classes(view.points, view.classes, view.ct)
                else:
                    nearest.add(view)
                frames += 1
            period += 1
            if route.s >= route.length and np.hypot(*(pos[:2] - goal)) < 0.1:
                break
        else:
            log.warning("survey of %s stopped at the %g s limit", info.name, params.max_time)
    if nearest is not None:
        nearest.write(estimate)
    truth = rasterise(info, spec)
    arena = arena_mask(info, spec)
    ambiguous = ambiguous_cells(info, spec) & arena
    score = compare(estimate, truth, arena & ~ambiguous)
    report = {
        "scenario": info.name,
        "backend": backend,
        "fusion": params.fusion,
        **score.as_dict(),
        "ambiguous_cells": int(ambiguous.sum()),
        "all_cells": compare(estimate, truth, arena).as_dict(),
        "frames": frames,
        "sim_time": world.time,
        **provenance.stamp(),
    }
    log.info("survey of %s: coverage %.3f from %d frames", info.name, score.coverage, frames)
    return report, estimate, truth


# Colours of the map classes: unknown, free, obstacle, mud, water.
_COLOURS = ["#bdbdbd", "#f3f3ea", "#303236", "#a9784c", "#2c66d8"]  # mud earth-brown
_NAMES = ["unknown", "free", "obstacle", "mud", "water"]


def save_png(estimate: OccupancyMap, truth: OccupancyMap, path: str | Path) -> None:
    """Write the estimated map beside the truth as a PNG (matplotlib's Agg canvas, no display)."""
    # The object API with an explicit Agg canvas leaves pyplot's global backend alone.
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    cmap = ListedColormap(_COLOURS)
    norm = BoundaryNorm(np.arange(-1.5, len(Terrain) + 0.5), cmap.N)
    x0, x1, y0, y1 = estimate.spec.bounds
    aspect = (y1 - y0) / (x1 - x0)
    fig = Figure(figsize=(12, 12 * aspect / 2 + 1.2), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, sharey=True)
    for ax, grid, title in ((axes[0], estimate, "survey map"), (axes[1], truth, "ground truth")):
        ax.imshow(
            grid.terrain(),
            origin="lower",
            extent=(x0, x1, y0, y1),
            cmap=cmap,
            norm=norm,
            interpolation="nearest",
        )
        ax.set_title(title)
        ax.set_xlabel("x (m)")
    axes[0].set_ylabel("y (m)")
    swatches = [
        Patch(facecolor=c, edgecolor="k", lw=0.6, label=n)
        for c, n in zip(_COLOURS, _NAMES, strict=True)
    ]  # edged: free reads on white
    fig.legend(handles=swatches, loc="outside lower center", ncols=len(_NAMES))
    fig.savefig(path, dpi=100)
