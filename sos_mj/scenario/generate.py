"""Random scenarios: MJCF arenas with obstacles, mud and water, and a guaranteed safe route.

:func:`generate_scenario` draws a scenario from a seed and returns its MJCF
text; the same seed and options give the same text, byte for byte.

The arena is centred on the origin. ``start`` lies near the west end and faces
the goal, ``goal`` near the east end. Obstacles are yawed boxes or upright
cylinders 0.6 m tall; mud (C_t drawn in [0.3, 0.8]) and water are thin boxes or
cylinders laid on the floor. About half the mud and water is put near the
straight line start→goal, where the UGV driving at the goal meets it. Rules
that every placement keeps:

* obstacles and water keep :data:`KEEP_OUT` m away from start and goal, mud
  :data:`MUD_KEEP_OUT` m;
* two obstacles either overlap (making one compound obstacle) or leave at
  least :data:`GAP` m between them, so no gap is too tight for the UGV to
  tell; water keeps :data:`GAP` m from obstacles and other water; mud does not
  overlap obstacles, water or other mud;
* every feature lies inside the arena.

The floor is a plane unless ``relief`` is given: then it is a heightfield of
gentle relief, a few long sinusoids (wavelengths :data:`RELIEF_WAVELENGTH` m)
drawn from the same generator and scaled to ``relief`` m peak to peak, flattened
to a level plateau under every mud and water patch and :data:`PLATEAU_MARGIN` m
around it, and blended back to the relief over :data:`PLATEAU_BLEND` m. No
slope exceeds :data:`MAX_SLOPE_DEG`°. The layout is the one the same seed gives
on a plane; only the floor changes.

A draw is kept only if it loads (:func:`~sos_mj.scenario.load.load_scenario_text`,
in memory) and the route check it is given finds a route from start to goal with
:data:`CLEARANCE` m of room (a corridor at least :data:`GAP` m wide) that never
enters water: the check is injected, since it plans on the ground truth, above
this package (:func:`sos_mj.experiments.safe_route.safe_path`, wired in by
:mod:`sos_mj.experiments.generate`). Otherwise the layout is drawn again from the
same generator, up to ``max_attempts`` times, and then :class:`GenerationError`
is raised.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
from collections.abc import Callable
from pathlib import Path
from typing import Literal

import numpy as np

from sos_mj.files import write_text_atomic
from sos_mj.scenario.format import ScenarioError, check_map_budget
from sos_mj.scenario.load import load_scenario_text
from sos_mj.scenario.semantics import ScenarioInfo

GAP = 0.8  # m, narrowest corridor a generated scenario relies on
# m, room kept on each side of the guaranteed route: half the gap, plus half a
# cell's diagonal for the truth raster, which marks a cell by its centre only
CLEARANCE = 0.5 * GAP + 0.05
KEEP_OUT = 1.0  # m, from start and goal to any obstacle or water
MUD_KEEP_OUT = 0.5  # m, from start and goal to any mud
END_OFFSET = (0.8, 1.5)  # m, range of the start's (goal's) distance from the west (east) edge
END_SPREAD = 0.3  # start and goal y within ± this fraction of the arena depth
CT_RANGE = (0.3, 0.8)  # C_t of generated mud
OBSTACLE_HALF_HEIGHT = 0.3  # m
SLAB_Z = 0.003  # m, centre height and half thickness of mud and water geoms
MIN_SIZE = (4.0, 2.5)  # m, smallest arena accepted
MAX_ATTEMPTS = 200  # layouts tried before giving up
# most geoms one arena takes (all classes): this many per m² of floor, and never more than
# MAX_FEATURES, so placing them stays quick (every new one is checked against the others)
FEATURE_DENSITY = 0.2  # per m²
MAX_FEATURES = 40
PLACE_TRIES = 60  # positions tried for one feature before the layout is drawn again
MAX_RELIEF = 0.1  # m, largest peak-to-peak relief accepted
RELIEF_CELL = 0.2  # m, heightfield grid spacing (about)
RELIEF_WAVES = 4  # sinusoids summed into the relief
RELIEF_WAVELENGTH = (4.0, 10.0)  # m, range of their wavelengths
RELIEF_BASE = 0.1  # m, thickness of the heightfield's solid base below its lowest point
PLATEAU_MARGIN = 0.3  # m, level ground kept around each mud and water footprint
PLATEAU_BLEND = 1.5  # m, distance over which the relief rises back from a plateau
MAX_SLOPE_DEG = 5.0  # steepest slope of generated relief
RELIEF_TRIES = 20  # reliefs drawn for one layout before the layout is drawn again

ShapeKind = Literal["box", "cylinder"]
# the route check a draw must pass: (its semantics, the room needed, m) -> has a route
RouteCheck = Callable[[ScenarioInfo, float], bool]


class GenerationError(RuntimeError):
    """No valid scenario was found for the seed and options; the message is one line."""


# ---------------------------------------------------------------------------------------------
# Shapes


@dataclasses.dataclass(frozen=True)
class _Shape:
    """A generated footprint: a box (half sizes hx, hy, yawed) or a cylinder (radius hx)."""

    kind: ShapeKind
    x: float
    y: float
    hx: float
    hy: float
    yaw_deg: float = 0.0

    def sdf(self, xy: np.ndarray) -> np.ndarray:
        """Signed distance (m) of the points (..., 2) to the footprint, negative inside."""
        d = np.asarray(xy, dtype=float) - (self.x, self.y)
        if self.kind == "cylinder":
            return np.linalg.norm(d, axis=-1) - self.hx
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        local = np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)
        q = np.abs(local) - (self.hx, self.hy)
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
        return outside + np.minimum(np.max(q, axis=-1), 0.0)

    def outline(self, spacing: float = 0.05) -> np.ndarray:
        """Points (k, 2) along the footprint's boundary, at most ``spacing`` m apart."""
        if self.kind == "cylinder":
            n = max(16, math.ceil(2 * math.pi * self.hx / spacing))
            t = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
            return np.stack([self.x + self.hx * np.cos(t), self.y + self.hx * np.sin(t)], axis=-1)
        corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * (self.hx, self.hy)
        pts = []
        for a, b in zip(corners, np.roll(corners, -1, axis=0), strict=True):
            n = max(2, math.ceil(np.linalg.norm(b - a) / spacing))
            t = np.linspace(0.0, 1.0, n, endpoint=False)[:, None]
            pts.append(a + t * (b - a))
        local = np.concatenate(pts)
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        return np.stack(
            [
                self.x + c * local[:, 0] - s * local[:, 1],
                self.y + s * local[:, 0] + c * local[:, 1],
            ],
            axis=-1,
        )

    def distance_to(self, other: _Shape) -> float:
        """Gap (m) between two footprints, up to the outline spacing; <= 0 when they overlap."""
        if (
            other.sdf(np.array([self.x, self.y])) <= 0
            or self.sdf(np.array([other.x, other.y])) <= 0
        ):
            return -1.0
        return float(min(other.sdf(self.outline()).min(), self.sdf(other.outline()).min()))

    def mjcf(self, name: str, z: float, half_height: float) -> str:
        pos = f'pos="{_num(self.x)} {_num(self.y)} {_num(z, 3)}"'
        if self.kind == "cylinder":
            size = f'size="{_num(self.hx)} {_num(half_height, 3)}"'
            return f'<geom name="{name}" type="cylinder" {pos} {size}/>'
        size = f'size="{_num(self.hx)} {_num(self.hy)} {_num(half_height, 3)}"'
        return f'<geom name="{name}" type="box" {pos} {size} euler="0 0 {_num(self.yaw_deg, 1)}"/>'


def _num(value: float, digits: int = 2) -> str:
    """Fixed-point text of ``value``; never ``-0.00``."""
    return f"{round(value, digits) + 0.0:.{digits}f}"


def _r(value: float, digits: int = 2) -> float:
    return round(float(value), digits) + 0.0


# ---------------------------------------------------------------------------------------------
# Layout sampling


@dataclasses.dataclass(frozen=True)
class _Layout:
    start: tuple[float, float, float]  # x, y m; yaw deg
    goal: tuple[float, float]
    obstacles: tuple[_Shape, ...]
    mud: tuple[tuple[_Shape, float], ...]  # shape, C_t
    water: tuple[_Shape, ...]


# Shape draws per class: P(box), box half-size ranges (hx, hy), cylinder radius range; m.
_OBSTACLE = (0.6, (0.2, 1.5), (0.15, 0.5), (0.2, 0.6))
_MUD = (0.6, (0.5, 1.6), (0.4, 1.2), (0.5, 1.2))
_WATER = (0.6, (0.4, 1.4), (0.3, 1.0), (0.4, 1.0))
# Chance that a feature is put near the straight line start→goal rather than anywhere.
_P_ON_ROUTE = {"obstacle": 0.3, "mud": 0.5, "water": 0.5}
_ROUTE_OFFSET = 1.5  # m, largest distance of such a feature's centre from the line


def _draw_shape(rng: np.random.Generator, draw, centre: tuple[float, float]) -> _Shape:
    p_box, hx_range, hy_range, r_range = draw
    x, y = _r(centre[0]), _r(centre[1])
    if rng.random() < p_box:
        hx, hy = _r(rng.uniform(*hx_range)), _r(rng.uniform(*hy_range))
        return _Shape("box", x, y, hx, hy, _r(rng.uniform(0.0, 180.0), 1))
    r = _r(rng.uniform(*r_range))
    return _Shape("cylinder", x, y, r, r)


def _inside_arena(shape: _Shape, bounds) -> bool:
    x0, x1, y0, y1 = bounds
    if shape.kind == "cylinder":
        pts = np.array(
            [[shape.x - shape.hx, shape.y - shape.hx], [shape.x + shape.hx, shape.y + shape.hx]]
        )
    else:
        pts = shape.outline(spacing=10.0)  # the corners
    return bool(
        (pts[:, 0] >= x0).all()
        and (pts[:, 0] <= x1).all()
        and (pts[:, 1] >= y0).all()
        and (pts[:, 1] <= y1).all()
    )


def _sample_layout(
    rng: np.random.Generator, size: tuple[float, float], counts: dict[str, int]
) -> _Layout | None:
    w, d = size
    bounds = (-w / 2, w / 2, -d / 2, d / 2)
    sx = _r(bounds[0] + rng.uniform(*END_OFFSET))
    sy = _r(rng.uniform(-END_SPREAD * d, END_SPREAD * d))
    gx = _r(bounds[1] - rng.uniform(*END_OFFSET))
    gy = _r(rng.uniform(-END_SPREAD * d, END_SPREAD * d))
    yaw = _r(math.degrees(math.atan2(gy - sy, gx - sx)), 1)
    ends = np.array([[sx, sy], [gx, gy]])
    along = (ends[1] - ends[0]) / np.linalg.norm(ends[1] - ends[0])
    normal = np.array([-along[1], along[0]])

    placed: dict[str, list[_Shape]] = {"obstacle": [], "water": [], "mud": []}
    draws = {"obstacle": _OBSTACLE, "water": _WATER, "mud": _MUD}
    for label in ("obstacle", "water", "mud"):
        for _ in range(counts[label]):
            for _try in range(PLACE_TRIES):
                if rng.random() < _P_ON_ROUTE[label]:
                    t = rng.uniform(0.2, 0.8)
                    centre = (
                        ends[0]
                        + t * (ends[1] - ends[0])
                        + rng.uniform(-1, 1) * _ROUTE_OFFSET * normal
                    )
                else:
                    centre = np.array(
                        [rng.uniform(bounds[0], bounds[1]), rng.uniform(bounds[2], bounds[3])]
                    )
                shape = _draw_shape(rng, draws[label], (float(centre[0]), float(centre[1])))
                if _fits(shape, label, placed, ends, bounds):
                    placed[label].append(shape)
                    break
            else:
                return None
    mud = tuple((shape, _r(rng.uniform(*CT_RANGE))) for shape in placed["mud"])
    return _Layout((sx, sy, yaw), (gx, gy), tuple(placed["obstacle"]), mud, tuple(placed["water"]))


def _fits(
    shape: _Shape, label: str, placed: dict[str, list[_Shape]], ends: np.ndarray, bounds
) -> bool:
    if not _inside_arena(shape, bounds):
        return False
    keep_out = MUD_KEEP_OUT if label == "mud" else KEEP_OUT
    if (shape.sdf(ends) < keep_out).any():
        return False
    for other_label, others in placed.items():
        for other in others:
            gap = shape.distance_to(other)
            if label == "mud" or other_label == "mud":
                ok = gap > 0.0
            elif label == other_label == "obstacle":
                ok = gap <= 0.0 or gap >= GAP
            else:
                ok = gap >= GAP
            if not ok:
                return False
    return True


# ---------------------------------------------------------------------------------------------
# MJCF text


def _to_mjcf(
    layout: _Layout,
    name: str,
    header: str,
    size: tuple[float, float],
    relief: tuple[np.ndarray, float] | None = None,
) -> str:
    """MJCF text of a layout; ``relief`` is (normalised elevation (nrow, ncol), peak to peak m)
    for a heightfield floor, None for the plane."""
    sx, sy, yaw = layout.start
    gx, gy = layout.goal
    lines = [
        "<!--",
        *(f"  {line}" for line in header.splitlines()),
        "-->",
        f'<mujoco model="{name}">',
    ]
    if layout.mud:
        lines.append("  <custom>")
        for i, (_, ct) in enumerate(layout.mud, start=1):
            lines.append(f'    <numeric name="ct_mud_{i:02d}" data="{_num(ct)}"/>')
        lines.append("  </custom>")
    half = f"{_num(size[0] / 2)} {_num(size[1] / 2)}"
    if relief is None:
        floor = f'<geom name="floor" type="plane" size="{half} 0.1"/>'
    else:
        elevation, peak = relief
        nrow, ncol = elevation.shape
        lines += [
            "  <asset>",
            f'    <hfield name="terrain" nrow="{nrow}" ncol="{ncol}" '
            f'size="{half} {_num(peak, 4)} {_num(RELIEF_BASE)}" elevation="',
            *("      " + " ".join(f"{v:.4f}" for v in row) for row in elevation),
            '    "/>',
            "  </asset>",
        ]
        floor = '<geom name="floor" type="hfield" hfield="terrain"/>'
    lines += [
        "  <worldbody>",
        f"    {floor}",
        f'    <site name="start" pos="{_num(sx)} {_num(sy)} 0" euler="0 0 {_num(yaw, 1)}"/>',
        f'    <site name="goal" pos="{_num(gx)} {_num(gy)} 0"/>',
    ]
    for i, shape in enumerate(layout.obstacles, start=1):
        lines.append(
            "    " + shape.mjcf(f"obstacle_{i:02d}", OBSTACLE_HALF_HEIGHT, OBSTACLE_HALF_HEIGHT)
        )
    for i, (shape, _) in enumerate(layout.mud, start=1):
        lines.append("    " + shape.mjcf(f"mud_{i:02d}", SLAB_Z, SLAB_Z))
    for i, shape in enumerate(layout.water, start=1):
        lines.append("    " + shape.mjcf(f"water_{i:02d}", SLAB_Z, SLAB_Z))
    lines += ["  </worldbody>", "</mujoco>", ""]
    return "\n".join(lines)


def _draw_relief(
    rng: np.random.Generator, layout: _Layout, size: tuple[float, float], relief: float
) -> np.ndarray | None:
    """Normalised elevation (nrow, ncol) in [0, 1], rows north to south as MJCF stores them,
    with level plateaus under mud and water; None if it came out steeper than allowed."""
    w, d = size
    ncol, nrow = round(w / RELIEF_CELL) + 1, round(d / RELIEF_CELL) + 1
    x, y = np.linspace(-w / 2, w / 2, ncol), np.linspace(d / 2, -d / 2, nrow)
    xy = np.stack(np.meshgrid(x, y), axis=-1)
    raw = np.zeros((nrow, ncol))
    for _ in range(RELIEF_WAVES):
        heading = rng.uniform(0.0, math.pi)
        k = 2 * math.pi / rng.uniform(*RELIEF_WAVELENGTH)
        phase, amplitude = rng.uniform(0.0, 2 * math.pi), rng.uniform(0.5, 1.0)
        along = xy[..., 0] * math.cos(heading) + xy[..., 1] * math.sin(heading)
        raw += amplitude * np.sin(k * along + phase)
    # patches whose blends would meet share one plateau; the groups' blends never overlap
    patches = [shape for shape, _ in layout.mud] + list(layout.water)
    reach = PLATEAU_MARGIN + PLATEAU_BLEND
    group = list(range(len(patches)))
    for i in range(len(patches)):
        for j in range(i):
            if patches[i].distance_to(patches[j]) < 2 * reach:
                gi, gj = group[i], group[j]
                group = [gj if g == gi else g for g in group]
    height = raw.copy()
    for g in sorted(set(group)):
        dist = np.min([p.sdf(xy) for p, pg in zip(patches, group, strict=True) if pg == g], axis=0)
        t = np.clip((reach - dist) / PLATEAU_BLEND, 0.0, 1.0)
        weight = t * t * (3.0 - 2.0 * t)  # smoothstep: 1 on the plateau, 0 beyond the blend
        level = float(raw[weight == 1.0].mean())
        height += weight * (level - raw)
        height[weight == 1.0] = level
    span = float(np.ptp(height))
    if span <= 1e-9:
        return None
    elevation = np.round((height - height.min()) / span, 4)
    gy, gx = np.gradient(elevation * relief, y, x)
    if math.degrees(math.atan(float(np.hypot(gx, gy).max()))) > MAX_SLOPE_DEG:
        return None
    return elevation


def _load_text(text: str, name: str) -> ScenarioInfo:
    """Check MJCF text with the scenario loader, in memory, and return its semantics."""
    return load_scenario_text(text, f"{name}.xml").info


# ---------------------------------------------------------------------------------------------
# Public entry points


def generate_scenario(
    seed: int,
    size: tuple[float, float] = (16.0, 10.0),
    n_obstacles: int = 8,
    n_mud: int = 2,
    n_water: int = 2,
    *,
    name: str | None = None,
    max_attempts: int = MAX_ATTEMPTS,
    relief: float = 0.0,
    route: RouteCheck,
) -> str:
    """MJCF text of a random scenario drawn from ``seed``, whose route ``route`` accepts.

    size: arena (width along x, depth along y), m, at least :data:`MIN_SIZE`, its maps
    within :data:`~sos_mj.scenario.format.MAX_MAP_CELLS`.
    n_obstacles, n_mud, n_water: how many geoms of each class.
    name: the model name (default ``random_<seed>``).
    max_attempts: layouts drawn before :class:`GenerationError` is raised.
    relief: peak-to-peak height (m, 0 to :data:`MAX_RELIEF`) of a heightfield floor;
    0 (the default) gives the plane floor.

    route: the check a draw must pass, called as ``route(info, CLEARANCE)``; the
    command line's generator (:func:`sos_mj.experiments.generate.generate_scenario`)
    gives the ground-truth A* of :func:`sos_mj.experiments.safe_route.safe_path`.

    The text always loads with :func:`~sos_mj.scenario.load.load_scenario` and
    ``route`` accepts it with :data:`CLEARANCE` m of room. Raises ValueError for
    bad arguments.
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    w, d = (float(v) for v in size)
    if not (math.isfinite(w) and math.isfinite(d)) or w < MIN_SIZE[0] or d < MIN_SIZE[1]:
        raise ValueError(
            f"size must be at least {MIN_SIZE[0]:g} x {MIN_SIZE[1]:g} m, got {w:g} x {d:g}"
        )
    check_map_budget(w, d)  # ScenarioError (a ValueError) before any map is made
    counts = {"obstacle": n_obstacles, "mud": n_mud, "water": n_water}
    for label, n in counts.items():
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise ValueError(f"number of {label} geoms must be a non-negative integer, got {n!r}")
    limit = min(MAX_FEATURES, int(FEATURE_DENSITY * w * d))
    if sum(counts.values()) > limit:
        raise ValueError(
            f"{sum(counts.values())} obstacles, mud and water geoms are too many for a "
            f"{w:g} x {d:g} m arena: at most {limit} ({FEATURE_DENSITY:g} per m², "
            f"{MAX_FEATURES} in all)"
        )
    if max_attempts < 1:
        raise ValueError(f"max_attempts must be at least 1, got {max_attempts!r}")
    if (
        isinstance(relief, bool)
        or not isinstance(relief, (int, float, np.integer, np.floating))
        or not 0.0 <= relief <= MAX_RELIEF
    ):
        raise ValueError(f"relief must be between 0 and {MAX_RELIEF:g} m, got {relief!r}")
    relief = float(relief)
    seed = int(seed)
    counts = {k: int(v) for k, v in counts.items()}
    # the name goes into the header comment too, where XML forbids "--"
    if name is not None and (not re.fullmatch(r"[A-Za-z0-9_-]+", name) or "--" in name):
        raise ValueError(f"name must be ASCII letters, digits, '_' or single '-', got {name!r}")
    call = (
        f"generate_scenario(seed={seed}, size=({w:g}, {d:g}), n_obstacles={counts['obstacle']}, "
        f"n_mud={counts['mud']}, n_water={counts['water']}"
        + (f", relief={relief:g}" if relief else "")
        + (f", name={name!r})" if name else ")")
    )
    header = (
        # the public entry point the call above names (the shipped suite's files say so too)
        f"Random scenario from sos_mj.experiments.generate:\n{call}\n"
        f"Start near the west end facing the goal near the east end; a route at least "
        f"{GAP:g} m wide avoids all water."
    )
    if relief:
        header += (
            f"\nThe floor is a heightfield of gentle relief ({relief:g} m peak to peak), "
            f"level under mud and water."
        )

    model = name or f"random_{seed}"
    rng = np.random.default_rng(seed)
    for _ in range(max_attempts):
        layout = _sample_layout(rng, (w, d), counts)
        if layout is None:
            continue
        text = _to_mjcf(layout, model, header, (w, d))
        try:
            info = _load_text(text, model)
        except ScenarioError:
            continue
        if not route(info, CLEARANCE):
            continue
        if not relief:
            return text
        for _try in range(RELIEF_TRIES):
            elevation = _draw_relief(rng, layout, (w, d), relief)
            if elevation is not None:
                break
        else:
            continue
        text = _to_mjcf(layout, model, header, (w, d), (elevation, relief))
        try:
            _load_text(text, model)
        except ScenarioError:
            continue
        return text
    raise GenerationError(
        f"no valid scenario for seed {seed} after {max_attempts} attempts "
        f"({w:g} x {d:g} m, {n_obstacles} obstacles, {n_mud} mud, {n_water} water): "
        f"try a larger arena or fewer geoms"
    )


def write_scenario(text: str, path: str | os.PathLike) -> Path:
    """Write scenario text (UTF-8) to ``path`` atomically (:func:`sos_mj.files.write_text_atomic`);
    return the path. The directory must exist, and ``path`` be absent or a regular file
    (:class:`~sos_mj.files.OutputError` otherwise)."""
    if not isinstance(text, str):
        raise TypeError(f"text must be str, got {type(text).__name__}")
    return write_text_atomic(path, text)
