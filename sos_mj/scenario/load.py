"""Loading and validation: scenario files (or text) read, checked and made a :class:`Scenario`.

A scenario is plain MJCF in the format of :mod:`sos_mj.scenario.format` (see README,
"Scenario format"). :func:`load_scenario` reads a file, :func:`load_scenario_text` takes
the text (and its included and asset files) from memory; both check it, extract its
:class:`~sos_mj.scenario.semantics.ScenarioInfo` and the floor heights the world is built
on (:class:`Ground`). :mod:`sos_mj.scenario.compose` makes the simulated world of it.

The floor is a plane or a heightfield. On a heightfield the loader asks the
compiled scenario for the floor's height by casting a ray straight down onto the
floor geom (``mj_rayHfield``, MuJoCo's own triangulation of the hfield). The
robots start on the highest floor point under the UGV's wheels; each
mud or water slab is laid on the highest floor point under its footprint, and a
patch whose floor varies by more than :data:`RELIEF_TOLERANCE` is rejected, so a
wheel never meets more than a millimetre-sized step at a slab's edge.

Every number of the file must be finite, the arena's maps must fit
:data:`~sos_mj.scenario.format.MAX_MAP_CELLS` cells of
:data:`~sos_mj.scenario.format.MAP_RES` m, and C_t must lie in (0, 1].
Included files and asset files (``<include file=…>``, meshes, heightfields,
textures, skins) resolve against the scenario file's own folder, as MuJoCo's
``from_file`` does, from any working directory; they must be relative paths
that stay inside that folder. Their contents travel with the :class:`Scenario`
(``include`` and ``assets``), so a world composed from it needs no files, and
:func:`load_scenario_text` loads such a scenario again from them alone (MuJoCo
compiles it from strings, its files in an in-memory VFS).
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

from sos_mj.scenario.format import (
    CT,
    DEFAULT_CT,
    FLOOR,
    GOAL,
    MUD,
    OBSTACLE,
    START,
    SUPPORTED_GEOMS,
    WATER,
    ScenarioError,
    check_map_budget,
)
from sos_mj.scenario.semantics import Footprint, MudPatch, ScenarioInfo
from sos_mj.sim import paths, rosbot

RELIEF_TOLERANCE = 0.005  # m, largest variation of a heightfield floor under a mud or water patch
MAX_EXTENT = 1e4  # m, farthest any geom or site may lie from the origin, and largest size
MAX_FILE_BYTES = 64 * 2**20  # largest scenario, included or asset file read
# attributes that hold names or file paths, never numbers ("inf" is a fine name)
_TEXT_ATTRIBUTES = frozenset(
    {"name", "class", "childclass", "model", "prefix", "material", "texture", "mesh", "hfield"}
    | {"skin", "joint", "joint1", "joint2", "body", "body1", "body2", "site", "geom", "geom1"}
    | {"geom2", "tendon", "actuator", "target", "objname", "refname", "key", "content_type"}
)

__all__ = ["Ground", "Scenario", "ScenarioError", "load_scenario", "load_scenario_text"]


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
        text = _decode(_read_bytes(path))
    except ScenarioError as err:
        raise ScenarioError(f"{path}: {err}") from None
    return _load(text, path, _Folder(path.parent))


def load_scenario_text(
    text: str,
    name: str = "scenario",
    *,
    include: Mapping[str, bytes] | None = None,
    assets: Mapping[str, bytes] | None = None,
) -> Scenario:
    """Check scenario text and make a :class:`Scenario` of it, with no file read or written.

    ``name`` labels the errors (as the path does for a file) and names a model
    without a ``model`` attribute (its stem). ``include`` holds the files its
    ``<include>`` elements name (the name as written → UTF-8 bytes) and
    ``assets`` its asset files (MuJoCo's key: the name under the
    ``<compiler>`` folder → bytes), as :attr:`Scenario.include` and
    :attr:`Scenario.assets` hold them; the same rules as for files beside a
    scenario apply (relative names that stay inside the folder, every one
    present). Text and files equal to a file's load to an equal Scenario (its
    ``path`` aside) and the same compiled model. Raises ScenarioError with a
    one-line reason starting with ``name``.
    """
    if not isinstance(text, str):
        raise TypeError(f"text must be str, got {type(text).__name__}")
    try:
        try:
            raw = text.encode("utf-8")
        except UnicodeEncodeError as err:
            raise ScenarioError(
                f"text is not valid Unicode ({err.reason} at offset {err.start})"
            ) from None
        _check_size(len(raw), "text")
        text = _decode(raw, "text")
    except ScenarioError as err:
        raise ScenarioError(f"{name}: {err}") from None
    return _load(text, Path(name), _Memory(include or {}, assets or {}))


def _load(text: str, path: Path, files: _Folder | _Memory) -> Scenario:
    try:
        root = _parse(text)
        _check_numbers(root)
        include, assets = _referenced_files(files, root)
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


def _check_size(size: int, what: str) -> None:
    if size > MAX_FILE_BYTES:
        raise ScenarioError(
            f"{what} is {size / 2**20:.0f} MiB, more than the limit of "
            f"{MAX_FILE_BYTES // 2**20} MiB"
        )


def _read_bytes(path: Path, what: str = "file") -> bytes:
    try:
        _check_size(path.stat().st_size, what)
        return path.read_bytes()
    except OSError as err:
        raise ScenarioError(f"cannot read {what}: {err.strerror or err}") from None


def _decode(raw: bytes, what: str = "file") -> str:
    """The bytes as text; MuJoCo reads UTF-8 only, so anything else is refused."""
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


def _relative(name: str, what: str) -> None:
    """Refuse absolute names (POSIX or Windows)."""
    if (
        PurePosixPath(name).is_absolute()
        or PureWindowsPath(name).is_absolute()
        or (PureWindowsPath(name).drive)
    ):
        raise ScenarioError(f"{what} {name!r}: must be a path relative to the scenario's folder")


def _inside(folder: Path, name: str, what: str) -> Path:
    """``folder/name``, refusing absolute names and names that leave ``folder``."""
    _relative(name, what)
    target = (folder / name).resolve()
    if not target.is_relative_to(folder.resolve()):
        raise ScenarioError(f"{what} {name!r}: leaves the scenario's folder")
    return target


class _Folder:
    """The files beside a scenario file: included and asset files are read from its folder."""

    def __init__(self, folder: Path):
        self.folder = folder

    def check(self, name: str, what: str) -> None:
        _inside(self.folder, name, what)

    def get(self, name: str, kind: str) -> bytes:
        """The file ``name`` of ``kind`` (``include file``, ``mesh file``, …)."""
        target = _inside(self.folder, name, kind)
        if not target.is_file():
            raise ScenarioError(f"{kind} {name!r}: not found beside the scenario")
        return _read_bytes(target, f"{kind} {name!r}")


class _Memory:
    """The files given with scenario text (:func:`load_scenario_text`), under the keys
    :class:`Scenario` keeps them by; names obey the rules of files beside a scenario."""

    def __init__(self, include: Mapping[str, bytes], assets: Mapping[str, bytes]):
        self.include, self.assets = dict(include), dict(assets)

    def check(self, name: str, what: str) -> None:
        _relative(name, what)
        if posixpath.normpath(name.replace("\\", "/")).split("/")[0] == "..":
            raise ScenarioError(f"{what} {name!r}: leaves the scenario's folder")

    def get(self, name: str, kind: str) -> bytes:
        """The file ``name`` of ``kind`` (``include file``, ``mesh file``, …)."""
        self.check(name, kind)
        given = self.include if kind == "include file" else self.assets
        if name not in given:
            which = "included" if given is self.include else "asset"
            raise ScenarioError(f"{kind} {name!r}: not among the {which} files given with the text")
        content = given[name]
        if not isinstance(content, bytes):
            raise ScenarioError(f"{kind} {name!r}: given as {type(content).__name__}, not bytes")
        _check_size(len(content), f"{kind} {name!r}")
        return content


def _referenced_files(files: _Folder | _Memory, root: ET.Element) -> tuple[dict, dict]:
    """The included files and asset files of a scenario, read from ``files``."""
    include: dict[str, bytes] = {}
    trees = [root]
    pending = [root]
    while pending:
        tree = pending.pop()
        for elem in tree.iter("include"):
            name = elem.get("file")
            if name is None or name in include:
                continue
            what = f"include file {name!r}"
            text = _decode(files.get(name, "include file"), what)
            include[name] = text.encode("utf-8")
            sub = _parse(text, what)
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
                    files.check(value or ".", f"compiler {key}")
                    dirs[key] = value
    assets: dict[str, bytes] = {}
    for tree in trees:
        for tag, (dir_key, attrs) in _ASSET_FILES.items():
            for elem in tree.iter(tag):
                for attr in attrs:
                    name = elem.get(attr)
                    if not name:
                        continue
                    files.check(name, f"{tag} file")  # the name alone must stay inside too
                    key = posixpath.join(dirs[dir_key], name) if dirs[dir_key] else name
                    assets[key] = files.get(key, f"{tag} file")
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


def _extract_info(model: mujoco.MjModel, default_name: str) -> ScenarioInfo:
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    name = model.names[: model.names.index(b"\0")].decode() or default_name
    bounds = _arena_bounds(model, data)
    start, goal = _site_xy(model, data, START), _site_xy(model, data, GOAL)
    start_yaw = _yaw_of_xmat(data.site(START).xmat)
    cts = _ct_numerics(model)
    obstacles, muds, waters = [], [], []
    for gid in range(model.ngeom):
        gname = model.geom(gid).name
        if gname == FLOOR:
            continue
        if gname.startswith(MUD):
            ct = cts.pop(gname, DEFAULT_CT)
            muds.append(MudPatch(_footprint(model, data, gid), ct))
        elif gname.startswith(WATER):
            waters.append(_footprint(model, data, gid))
        elif gname.startswith(OBSTACLE) or _collides(model, gid):
            obstacles.append(_footprint(model, data, gid))
    if cts:
        raise ScenarioError(f"numeric {CT}{next(iter(cts))} names no mud geom")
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
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, FLOOR) < 0:
        raise ScenarioError("missing geom 'floor'")
    floor = data.geom(FLOOR)
    gtype = model.geom(FLOOR).type[0]
    if gtype == mujoco.mjtGeom.mjGEOM_PLANE:
        hx, hy = model.geom(FLOOR).size[:2]
    elif gtype == mujoco.mjtGeom.mjGEOM_HFIELD:
        hx, hy = model.hfield_size[model.geom(FLOOR).dataid[0]][:2]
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
        if not num.name.startswith(CT):
            continue
        if len(num.data) != 1:
            raise ScenarioError(f"numeric {num.name} must hold one value")
        ct = float(num.data[0])
        if not 0.0 < ct <= 1.0:
            raise ScenarioError(f"numeric {num.name}: C_t = {ct:g} is outside (0, 1]")
        cts[num.name[len(CT) :]] = ct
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
    fid = model.geom(FLOOR).id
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
