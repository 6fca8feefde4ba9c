"""Scenario files: MJCF arenas that users author, loaded into a full sos_mj world.

A scenario is plain MJCF (see README, "Scenario format"). :func:`load_scenario`
reads it, checks it, extracts its :class:`~sos_mj.sim.semantics.ScenarioInfo`
and the floor heights the world is built on (:class:`Ground`), and
:func:`build_world` composes the simulated world: both robots attached at
``start``, mud and water physics and looks, arena walls, lights, cameras and
the solver settings below.

The floor is a plane or a heightfield. On a heightfield the loader asks the
compiled scenario for the floor's height by casting a ray straight down onto the
floor geom (``mj_rayHfield``, MuJoCo's own triangulation of the hfield). The
robots start on the highest floor point under the UGV's wheels; each
mud or water slab is laid on the highest floor point under its footprint, and a
patch whose floor varies by more than :data:`RELIEF_TOLERANCE` is rejected, so a
wheel never meets more than a millimetre-sized step at a slab's edge.

Every number of the file must be finite, the arena's maps must fit
:data:`MAX_MAP_CELLS` cells of :data:`MAP_RES` m, and C_t must lie in (0, 1].
Included files and asset files (``<include file=…>``, meshes, heightfields,
textures, skins) resolve against the scenario file's own folder, as MuJoCo's
``from_file`` does, from any working directory; they must be relative paths
that stay inside that folder. Their contents travel with the :class:`Scenario`
(``include`` and ``assets``), so a world composed from it needs no files.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import posixpath
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from pathlib import Path, PurePosixPath, PureWindowsPath

import mujoco
import numpy as np

from sos_mj.sim import groups, mud, paths, rosbot
from sos_mj.sim.semantics import Footprint, MudPatch, ScenarioInfo

# Solver settings of every sos_mj world (documented in README, "Physics").
TIMESTEP = 0.002  # s; divides the 0.1 s control period
INTEGRATOR = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
AIR_DENSITY = 1.225  # kg/m³, sea level
AIR_VISCOSITY = 1.8e-5  # Pa·s

DEFAULT_CT = 0.5  # C_t of a mud geom without a ct_<name> numeric
SLAB = 0.0005  # m, half thickness of the mud and water slabs laid on the floor
WALL_HEIGHT = 0.3  # m, arena boundary walls
WALL_THICKNESS = 0.05  # m
UAV_PERCH = 0.0425 + 0.068 + 0.04 + 0.0105  # m, Crazyflie body resting on the ROSbot's LiDAR
RELIEF_TOLERANCE = 0.005  # m, largest variation of a heightfield floor under a mud or water patch

# Memory budget of the arena's maps (occupancy, cost, truth rasters): at most this many
# MAP_RES m cells (an arena of 100 m x 100 m); larger arenas are refused before any is made.
MAP_RES = 0.1  # m, the missions' map resolution
MAX_MAP_CELLS = 1_000_000
MAX_EXTENT = 1e4  # m, farthest any geom or site may lie from the origin, and largest size
MAX_FILE_BYTES = 64 * 2**20  # largest scenario, included or asset file read
# geom types a scenario's obstacles, mud and water may have (the floor: plane or hfield)
SUPPORTED_GEOMS = ("box", "cylinder", "capsule", "sphere", "ellipsoid")
# attributes that hold names or file paths, never numbers ("inf" is a fine name)
_TEXT_ATTRIBUTES = frozenset(
    {"name", "class", "childclass", "model", "prefix", "material", "texture", "mesh", "hfield"}
    | {"skin", "joint", "joint1", "joint2", "body", "body1", "body2", "site", "geom", "geom1"}
    | {"geom2", "tendon", "actuator", "target", "objname", "refname", "key", "content_type"}
)

# Collision bits: bit 0 the world and the UGV, bit 1 the UAV (contype 2, conaffinity 1).
WORLD_CONTYPE, WORLD_CONAFFINITY = 1, 3


class ScenarioError(ValueError):
    """A scenario file that cannot be used; one line for the user, starting with the path."""


@dataclasses.dataclass(frozen=True)
class Ground:
    """Heights (m, world z) of the floor where the world is built on it.

    All equal the plane's height for a plane floor; on a heightfield they come
    from rays cast down onto the floor (see the module docstring).
    """

    start: float = 0.0  # highest floor point under the UGV's wheels at start
    goal: float = 0.0  # floor under the goal
    slabs: dict[str, float] = dataclasses.field(default_factory=dict)  # mud/water geom: slab base


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A loaded scenario: its source spec (unmodified), its semantics and its floor heights."""

    path: Path
    info: ScenarioInfo
    xml: str
    ground: Ground = dataclasses.field(default_factory=Ground)
    # files named by <include> (name as written -> bytes) and asset files (MuJoCo's key -> bytes)
    include: Mapping[str, bytes] = dataclasses.field(default_factory=dict)
    assets: Mapping[str, bytes] = dataclasses.field(default_factory=dict)

    def spec(self) -> mujoco.MjSpec:
        """The scenario's MjSpec, its included and asset files taken from memory."""
        return _spec_from(self.xml, self.include, self.assets)


def _spec_from(xml: str, include: Mapping[str, bytes], assets: Mapping[str, bytes]):
    return mujoco.MjSpec.from_string(
        xml, include=dict(include) or None, assets=dict(assets) or None
    )


def load_scenario(path: str | Path) -> Scenario:
    """Read and check a scenario file; raise ScenarioError with a one-line reason."""
    path = Path(path)
    if not path.is_file():
        raise ScenarioError(f"{path}: no such file")
    try:
        text = _read_text(path)
        root = _parse(text)
        _check_numbers(root)
        include, assets = _referenced_files(path.parent, root)
    except ScenarioError as err:
        raise ScenarioError(f"{path}: {err}") from None
    try:
        spec = _spec_from(text, include, assets)
        model = spec.compile()
    except Exception as err:  # MuJoCo raises ValueError with the parser's reason
        reason = " ".join(str(err).split())
        raise ScenarioError(f"{path}: invalid MJCF: {reason}") from None
    try:
        _check_model_finite(model)
        info = _extract_info(model, path.stem)
        _check_info(info)
        ground = _ground(model, info)
    except ScenarioError as err:
        # every message names the file, whichever check raised it
        raise ScenarioError(f"{path}: {err}") from None
    return Scenario(path=path, info=info, xml=text, ground=ground, include=include, assets=assets)


def _read_bytes(path: Path, what: str = "file") -> bytes:
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ScenarioError(
                f"{what} is {size / 2**20:.0f} MiB, more than the limit of "
                f"{MAX_FILE_BYTES // 2**20} MiB"
            )
        return path.read_bytes()
    except OSError as err:
        raise ScenarioError(f"cannot read {what}: {err.strerror or err}") from None


def _read_text(path: Path, what: str = "file") -> str:
    """The file as text; MuJoCo reads UTF-8 only, so anything else is refused."""
    raw = _read_bytes(path, what)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise ScenarioError(
            f"{what} is not UTF-8 text (byte 0x{raw[err.start]:02x} at offset {err.start}): "
            "save it as UTF-8"
        ) from None
    if "\0" in text:
        raise ScenarioError(f"{what} is not text (it holds NUL bytes)")
    return text


def _parse(text: str, what: str = "") -> ET.Element:
    try:
        return ET.fromstring(text)
    except ET.ParseError as err:
        line, col = err.position
        reason = str(err).split(":")[0]
        where = f"{what}: " if what else ""
        raise ScenarioError(
            f"{where}malformed XML at line {line}, column {col}: {reason}"
        ) from None
    except ValueError as err:  # e.g. an encoding declaration the text does not match
        raise ScenarioError(f"{what or 'file'}: unreadable XML: {err}") from None


def _element_label(elem: ET.Element) -> str:
    name = elem.get("name")
    return f"{elem.tag} '{name}'" if name else f"<{elem.tag}>"


def _check_numbers(root: ET.Element) -> None:
    """Refuse any number in the file that is not finite (nan, inf), before MuJoCo sees it."""
    for elem in root.iter():
        for key, value in elem.attrib.items():
            if key in _TEXT_ATTRIBUTES or key.startswith("file") or key.endswith("dir"):
                continue
            for token in value.split():
                try:
                    number = float(token)
                except ValueError:
                    continue
                if not math.isfinite(number):
                    raise ScenarioError(
                        f"{_element_label(elem)}: {key} holds a non-finite number ({token})"
                    )


# file attributes of asset elements, and which <compiler> folder each resolves in
_ASSET_FILES = {
    "mesh": ("meshdir", ("file",)),
    "hfield": ("meshdir", ("file",)),
    "skin": ("meshdir", ("file",)),
    "texture": (
        "texturedir",
        ("file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback"),
    ),
}


def _inside(folder: Path, name: str, what: str) -> Path:
    """``folder/name``, refusing absolute names and names that leave ``folder``."""
    if (
        PurePosixPath(name).is_absolute()
        or PureWindowsPath(name).is_absolute()
        or (PureWindowsPath(name).drive)
    ):
        raise ScenarioError(f"{what} {name!r}: must be a path relative to the scenario's folder")
    target = (folder / name).resolve()
    if not target.is_relative_to(folder.resolve()):
        raise ScenarioError(f"{what} {name!r}: leaves the scenario's folder")
    return target


def _referenced_files(folder: Path, root: ET.Element) -> tuple[dict, dict]:
    """The included files and asset files of a scenario, read from its folder."""
    include: dict[str, bytes] = {}
    trees = [root]
    pending = [root]
    while pending:
        tree = pending.pop()
        for elem in tree.iter("include"):
            name = elem.get("file")
            if name is None or name in include:
                continue
            target = _inside(folder, name, "include file")
            if not target.is_file():
                raise ScenarioError(f"include file {name!r}: not found beside the scenario")
            text = _read_text(target, f"include file {name!r}")
            include[name] = text.encode("utf-8")
            sub = _parse(text, f"include file {name!r}")
            _check_numbers(sub)
            trees.append(sub)
            pending.append(sub)
            if len(include) > 100:
                raise ScenarioError("more than 100 included files")
    dirs = {"meshdir": "", "texturedir": ""}
    for tree in trees:
        for comp in tree.iter("compiler"):
            asset_dir = comp.get("assetdir")
            for key in dirs:
                value = comp.get(key, asset_dir)
                if value is not None:
                    _inside(folder, value or ".", f"compiler {key}")
                    dirs[key] = value
    assets: dict[str, bytes] = {}
    for tree in trees:
        for tag, (dir_key, attrs) in _ASSET_FILES.items():
            for elem in tree.iter(tag):
                for attr in attrs:
                    name = elem.get(attr)
                    if not name:
                        continue
                    _inside(folder, name, f"{tag} file")  # the name alone must stay inside too
                    key = posixpath.join(dirs[dir_key], name) if dirs[dir_key] else name
                    target = _inside(folder, key, f"{tag} file")
                    if not target.is_file():
                        raise ScenarioError(f"{tag} file {key!r}: not found beside the scenario")
                    assets[key] = _read_bytes(target, f"{tag} file {key!r}")
    return include, assets


# the arrays of a compiled model a scenario sets, by object kind; all must be finite
_FINITE = {
    "geom": ("pos", "quat", "size", "rgba", "friction", "margin", "gap", "solref", "solimp"),
    "site": ("pos", "quat", "size", "rgba"),
    "body": ("pos", "quat", "ipos", "iquat", "mass", "inertia"),
}


def _check_model_finite(model: mujoco.MjModel) -> None:
    """Every number of geoms, sites, bodies, numerics and heightfields is finite, also after
    the compiler has combined them (a huge position plus a huge offset overflows)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    arrays = {
        "geom": [(k, getattr(model, f"geom_{k}")) for k in _FINITE["geom"]]
        + [("world position", data.geom_xpos), ("world frame", data.geom_xmat)],
        "site": [(k, getattr(model, f"site_{k}")) for k in _FINITE["site"]]
        + [("world position", data.site_xpos)],
        "body": [(k, getattr(model, f"body_{k}")) for k in _FINITE["body"]]
        + [("world position", data.xpos)],
        "hfield": [("size", model.hfield_size)],
    }
    for kind, named in arrays.items():
        for key, values in named:
            values = np.asarray(values, dtype=float)
            if values.size == 0:
                continue
            bad = ~np.isfinite(values.reshape(len(values), -1)).all(axis=1)
            if bad.any():
                i = int(np.argmax(bad))
                name = mujoco.mj_id2name(model, getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}"), i)
                label = f"{kind} '{name}'" if name else f"{kind} {i}"
                raise ScenarioError(f"{label}: {key} is not finite")
    for kind, values in (
        ("geom", data.geom_xpos),
        ("site", data.site_xpos),
        ("geom", model.geom_size),
    ):
        far = np.abs(np.asarray(values)).max(axis=1, initial=0.0) > MAX_EXTENT
        if values is model.geom_size:
            far[model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE] = False  # the map budget's
        if far.any():
            i = int(np.argmax(far))
            name = mujoco.mj_id2name(model, getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}"), i)
            what = "size" if values is model.geom_size else "position"
            raise ScenarioError(
                f"{kind} '{name or i}': {what} beyond {MAX_EXTENT:g} m (scenarios are arenas "
                "of at most a few hundred metres)"
            )
    if model.nhfielddata and not np.isfinite(model.hfield_data).all():
        raise ScenarioError("a heightfield holds non-finite elevations")
    for nid in range(model.nnumeric):
        num = model.numeric(nid)
        if not np.isfinite(num.data).all():
            raise ScenarioError(f"numeric {num.name}: holds a non-finite number")


def check_map_budget(width: float, depth: float) -> None:
    """Refuse an arena (m) whose maps of MAP_RES m cells would exceed MAX_MAP_CELLS."""
    cells = (width / MAP_RES) * (depth / MAP_RES)  # floats: an absurd size cannot overflow
    if not cells <= MAX_MAP_CELLS:
        side = math.sqrt(MAX_MAP_CELLS) * MAP_RES
        raise ScenarioError(
            f"arena {width:g} x {depth:g} m needs {cells:.3g} map cells of {MAP_RES:g} m, more "
            f"than the limit of {MAX_MAP_CELLS:,} cells (an arena of {side:g} x {side:g} m)"
        )


def _extract_info(model: mujoco.MjModel, default_name: str) -> ScenarioInfo:
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    name = model.names[: model.names.index(b"\0")].decode() or default_name
    bounds = _arena_bounds(model, data)
    start, goal = _site_xy(model, data, "start"), _site_xy(model, data, "goal")
    start_yaw = _yaw_of_xmat(data.site("start").xmat)
    cts = _ct_numerics(model)
    obstacles, muds, waters = [], [], []
    for gid in range(model.ngeom):
        gname = model.geom(gid).name
        if gname == "floor":
            continue
        if gname.startswith("mud"):
            ct = cts.pop(gname, DEFAULT_CT)
            muds.append(MudPatch(_footprint(model, data, gid), ct))
        elif gname.startswith("water"):
            waters.append(_footprint(model, data, gid))
        elif gname.startswith("obstacle") or _collides(model, gid):
            obstacles.append(_footprint(model, data, gid))
    if cts:
        raise ScenarioError(f"numeric ct_{next(iter(cts))} names no mud geom")
    return ScenarioInfo(
        name=name,
        bounds=bounds,
        start=(start[0], start[1], start_yaw),
        goal=goal,
        obstacles=tuple(obstacles),
        mud=tuple(muds),
        water=tuple(waters),
    )


def _arena_bounds(model, data) -> tuple[float, float, float, float]:
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor") < 0:
        raise ScenarioError("missing geom 'floor'")
    floor = data.geom("floor")
    gtype = model.geom("floor").type[0]
    if gtype == mujoco.mjtGeom.mjGEOM_PLANE:
        hx, hy = model.geom("floor").size[:2]
    elif gtype == mujoco.mjtGeom.mjGEOM_HFIELD:
        hx, hy = model.hfield_size[model.geom("floor").dataid[0]][:2]
    else:
        raise ScenarioError("geom 'floor' must be a plane or an hfield")
    if hx <= 0 or hy <= 0:
        raise ScenarioError(
            "geom 'floor' needs positive x and y half-sizes (an infinite plane has none)"
        )
    check_map_budget(2 * float(hx), 2 * float(hy))  # Python floats: inf, not a warning
    cx, cy = floor.xpos[:2]
    return (float(cx - hx), float(cx + hx), float(cy - hy), float(cy + hy))


def _site_xy(model, data, name: str) -> tuple[float, float]:
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name) < 0:
        raise ScenarioError(f"missing site '{name}'")
    x, y = data.site(name).xpos[:2]
    return float(x), float(y)


def _yaw_of_xmat(xmat) -> float:
    r = np.asarray(xmat).reshape(3, 3)
    return float(math.atan2(r[1, 0], r[0, 0]))


def _ct_numerics(model) -> dict[str, float]:
    cts = {}
    for nid in range(model.nnumeric):
        num = model.numeric(nid)
        if not num.name.startswith("ct_"):
            continue
        if len(num.data) != 1:
            raise ScenarioError(f"numeric {num.name} must hold one value")
        ct = float(num.data[0])
        if not 0.0 < ct <= 1.0:
            raise ScenarioError(f"numeric {num.name}: C_t = {ct:g} is outside (0, 1]")
        cts[num.name[3:]] = ct
    return cts


def _collides(model, gid: int) -> bool:
    return bool(model.geom_contype[gid] or model.geom_conaffinity[gid])


def _footprint(model, data, gid: int) -> Footprint:
    """Ground footprint of geom gid; only rotations about z (or lying capsules)."""
    name = model.geom(gid).name or f"geom{gid}"
    G = mujoco.mjtGeom
    gtype = G(int(model.geom_type[gid]))
    size = model.geom_size[gid]
    rot = data.geom_xmat[gid].reshape(3, 3)
    pos = data.geom_xpos[gid]
    center = (float(pos[0]), float(pos[1]))
    kind = gtype.name[7:].lower()
    if kind not in SUPPORTED_GEOMS:
        raise ScenarioError(
            f"geom '{name}': type {kind} is not supported in scenarios "
            f"(use {', '.join(SUPPORTED_GEOMS[:-1])} or {SUPPORTED_GEOMS[-1]})"
        )
    axis_z = rot[:, 2]
    upright = abs(abs(axis_z[2]) - 1.0) < 1e-6
    yaw = _yaw_of_xmat(rot) if upright else 0.0
    if gtype == G.mjGEOM_CAPSULE and abs(axis_z[2]) < 1e-6:
        yaw = math.atan2(axis_z[1], axis_z[0])
        top = pos[2] + size[0]
        return Footprint(name, "capsule", center, yaw, (float(size[1]), float(size[0])), float(top))
    if not upright:
        raise ScenarioError(f"geom '{name}': only rotations about the z axis are supported")
    if gtype == G.mjGEOM_BOX:
        return Footprint(
            name, "box", center, yaw, (float(size[0]), float(size[1])), float(pos[2] + size[2])
        )
    if gtype in (G.mjGEOM_CYLINDER, G.mjGEOM_CAPSULE):
        top = pos[2] + size[1] + (size[0] if gtype == G.mjGEOM_CAPSULE else 0.0)
        return Footprint(name, "ellipse", center, 0.0, (float(size[0]),) * 2, float(top))
    if gtype == G.mjGEOM_SPHERE:
        return Footprint(
            name, "ellipse", center, 0.0, (float(size[0]),) * 2, float(pos[2] + size[0])
        )
    if gtype == G.mjGEOM_ELLIPSOID:
        return Footprint(
            name, "ellipse", center, yaw, (float(size[0]), float(size[1])), float(pos[2] + size[2])
        )
    raise AssertionError(f"unhandled geom type {kind}")  # SUPPORTED_GEOMS lists those above


def _check_info(info: ScenarioInfo) -> None:
    for label, xy in (("start", info.start[:2]), ("goal", info.goal)):
        point = np.asarray(xy)
        if not info.in_bounds(point):
            raise ScenarioError(f"{label} ({xy[0]:g}, {xy[1]:g}) is outside the arena")
        if not info.in_bounds(point, pad=rosbot.RADIUS):
            raise ScenarioError(f"{label} ({xy[0]:g}, {xy[1]:g}) is too close to the arena wall")
        for shape in info.obstacles:
            if shape.contains(point, pad=rosbot.RADIUS):
                raise ScenarioError(
                    f"{label} ({xy[0]:g}, {xy[1]:g}) is inside obstacle '{shape.name}'"
                )
        for shape in info.water:
            if shape.contains(point, pad=rosbot.RADIUS):
                raise ScenarioError(
                    f"{label} ({xy[0]:g}, {xy[1]:g}) is inside water '{shape.name}'"
                )


# ---------------------------------------------------------------------------------------------
# Floor heights


def _ground(model: mujoco.MjModel, info: ScenarioInfo) -> Ground:
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    fid = model.geom("floor").id
    patches = [p.footprint for p in info.mud] + list(info.water)
    if model.geom_type[fid] == mujoco.mjtGeom.mjGEOM_PLANE:
        z = float(data.geom_xpos[fid][2])
        return Ground(start=z, goal=z, slabs={p.name: z for p in patches})
    floor = _HfieldHeights(model, data, fid)
    x, y, yaw = info.start
    c, s = math.cos(yaw), math.sin(yaw)
    contacts = np.array([[x + c * u - s * v, y + s * u + c * v] for u, v in _ugv_contacts_xy()])
    slabs = {}
    for patch in patches:
        z = floor.heights(_cover(patch, 0.5 * floor.cell))
        z = z[np.isfinite(z)]
        if z.size == 0:
            raise ScenarioError(f"geom '{patch.name}' does not lie on the floor")
        rise = float(z.max() - z.min())
        if rise > RELIEF_TOLERANCE:
            raise ScenarioError(
                f"the heightfield under '{patch.name}' varies by {1000 * rise:.0f} mm, more than "
                f"{1000 * RELIEF_TOLERANCE:g} mm: flatten the floor under mud and water"
            )
        slabs[patch.name] = float(z.max())
    return Ground(
        start=float(np.nanmax(floor.heights(contacts))),
        goal=float(floor.heights(np.array([info.goal]))[0]),
        slabs=slabs,
    )


class _HfieldHeights:
    """Height of a heightfield floor under world points, by rays cast straight down onto it."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, fid: int):
        self.model, self.data, self.fid = model, data, fid
        hid = model.geom_dataid[fid]
        hx, hy, zmax, _ = model.hfield_size[hid]
        nrow, ncol = model.hfield_nrow[hid], model.hfield_ncol[hid]
        self.cell = float(min(2 * hx / (ncol - 1), 2 * hy / (nrow - 1)))
        self.top = float(data.geom_xpos[fid][2] + zmax + 1.0)  # above every floor point

    def heights(self, xy: np.ndarray) -> np.ndarray:
        """Floor z under each point (k, 2); nan where the ray misses the floor."""
        down = np.array([0.0, 0.0, -1.0])
        out = np.full(len(xy), np.nan)
        for i, (x, y) in enumerate(np.asarray(xy, dtype=float)):
            pnt = np.array([x, y, self.top])
            dist = mujoco.mj_rayHfield(self.model, self.data, self.fid, pnt, down)
            if dist >= 0:
                out[i] = self.top - dist
        return out


def _cover(shape: Footprint, spacing: float) -> np.ndarray:
    """Points (k, 2) at most ``spacing`` m apart covering a footprint grown by ``spacing``."""
    r = shape.bounding_radius() + spacing
    n = max(2, math.ceil(2 * r / spacing) + 1)
    u = np.linspace(-r, r, n)
    grid = np.stack(np.meshgrid(u, u), axis=-1).reshape(-1, 2) + np.asarray(shape.center)
    return grid[shape.contains(grid, pad=spacing)]


@functools.cache
def _ugv_contacts_xy() -> tuple[tuple[float, float], ...]:
    """(x, y) in the UGV's base frame of its collision spheres (the wheels and their mud
    contacts)."""
    model = mujoco.MjSpec.from_file(str(paths.ROSBOT_XML)).compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    base = data.body("base")
    rot = base.xmat.reshape(3, 3)
    return tuple(
        tuple(float(v) for v in (rot.T @ (data.geom_xpos[g] - base.xpos))[:2])
        for g in range(model.ngeom)
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE and _collides(model, g)
    )


# ---------------------------------------------------------------------------------------------
# World composition


@dataclasses.dataclass(frozen=True)
class WorldOptions:
    """Choices for composing a world from a scenario."""

    with_uav: bool = True  # attach the Crazyflie (particle worlds leave it out)
    walls: bool = True  # add the arena's boundary walls


def build_world(scenario: Scenario, options: WorldOptions = WorldOptions()) -> mujoco.MjSpec:
    """The full simulated world of a scenario, as an uncompiled MjSpec."""
    spec = scenario.spec()
    info = scenario.info
    _set_options(spec)
    _add_assets(spec)
    ground = scenario.ground
    _style_scenario_geoms(spec, info, ground)
    if options.walls:
        _add_walls(spec, info)
    _add_lights_and_cameras(spec, info, ground)
    lift = _start_lift(info, ground)
    _attach_rosbot(spec, info, lift)
    if options.with_uav:
        _attach_crazyflie(spec, info, lift)
    return spec


def compile_world(scenario: Scenario, options: WorldOptions = WorldOptions()) -> mujoco.MjModel:
    return build_world(scenario, options).compile()


def _set_options(spec: mujoco.MjSpec) -> None:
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


def _add_assets(spec: mujoco.MjSpec) -> None:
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


def _style_scenario_geoms(spec: mujoco.MjSpec, info: ScenarioInfo, ground: Ground) -> None:
    mud_ct = {p.footprint.name: p.ct for p in info.mud}
    water = {w.name for w in info.water}
    obstacles = {o.name for o in info.obstacles}
    for geom in spec.geoms:
        if geom.name == "floor":
            mud.style(mud.FLOOR, geom)
            geom.group = groups.FLOOR
            geom.material = "sos_floor"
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
            geom.group, geom.contype, geom.conaffinity = (
                groups.OBSTACLE,
                WORLD_CONTYPE,
                WORLD_CONAFFINITY,
            )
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


def _add_walls(spec: mujoco.MjSpec, info: ScenarioInfo) -> None:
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


def _add_lights_and_cameras(spec: mujoco.MjSpec, info: ScenarioInfo, ground: Ground) -> None:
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


def _start_lift(info: ScenarioInfo, ground: Ground) -> float:
    """Height (m) of the ground the robots start on: the floor, or a mud slab's top."""
    start = np.array(info.start[:2])
    lift = ground.start
    for patch in info.mud:
        if patch.footprint.contains(start):
            lift = max(lift, ground.slabs[patch.footprint.name] + 2 * SLAB)
    return lift


def _attach_rosbot(spec: mujoco.MjSpec, info: ScenarioInfo, lift: float) -> None:
    robot = mujoco.MjSpec.from_file(str(paths.ROSBOT_XML))
    x, y, yaw = info.start
    frame = spec.worldbody.add_frame(pos=[x, y, lift], quat=_yaw_quat(yaw))
    body = frame.attach_body(robot.body("base"), "rosbot/", "")
    # chase camera: behind and above, looking along the robot's heading
    body.add_camera(name="chase", pos=[-1.8, 0, 1.0], xyaxes=[0, -1, 0, 0.252, 0, 0.968], fovy=60)


def _attach_crazyflie(spec: mujoco.MjSpec, info: ScenarioInfo, lift: float) -> None:
    quad = mujoco.MjSpec.from_file(str(paths.CRAZYFLIE_XML))
    x, y, yaw = info.start
    # the Crazyflie model's body sits 0.1 m above its frame
    frame = spec.worldbody.add_frame(pos=[x, y, lift + UAV_PERCH - 0.1], quat=_yaw_quat(yaw))
    frame.attach_body(quad.body("body"), "crazyflie/", "")


def _yaw_quat(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
