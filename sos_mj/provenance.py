"""Which code made a result: a content hash of the simulator and the libraries it computes with.

Every JSON the project writes (a mission's, the survey's, the fidelity report's, a
calibration's, the particle benchmark's) and every row of a campaign's ``results.csv``
carries :func:`code_version`, so that a result can be traced to the code that made it and a
campaign folder never mixes the rows of two versions (``sos-mj bench`` refuses to resume
into one made by other code, as it refuses another suite). It hashes the files, not a git
commit: it holds without git, and an uncommitted edit is another version too.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.metadata
from collections.abc import Iterable, Sequence
from pathlib import Path

from sos_mj.sim import paths

PACKAGE = Path(__file__).resolve().parent
# the libraries whose arithmetic is in the results: another release may change a last digit
LIBRARIES = ("mujoco", "numpy", "scipy", "numba")


def stamp() -> dict:
    """The fields every JSON output carries: ``code_version`` and ``library_versions``."""
    return {"code_version": code_version(), "library_versions": library_versions()}


def library_versions() -> dict[str, str]:
    """{name: installed version} of :data:`LIBRARIES`."""
    return dict(_installed())


@functools.cache
def _installed() -> tuple[tuple[str, str], ...]:
    return tuple((name, importlib.metadata.version(name)) for name in LIBRARIES)


@functools.cache
def code_version() -> str:
    """12 hex digits of SHA-256 over the package's Python sources, the models' MJCF and
    :func:`library_versions`: any edit to them, or another library release, gives another
    version. Computed once per process, from the files as they are when first asked (the
    code a process runs is the code it imported)."""
    files = [(PACKAGE.parent, p) for p in PACKAGE.rglob("*.py")] + [
        (paths.MODELS.parent, p) for p in paths.MODELS.rglob("*.xml")
    ]
    return content_hash(files, library_versions())


def content_hash(files: Sequence[tuple[Path, Path]], libraries: dict[str, str]) -> str:
    """:func:`digest` of (base, file) pairs, each file by its path below its base and its
    bytes, in the order of those paths, then of the {name: version} of ``libraries``."""
    named = sorted((path.relative_to(base).as_posix(), path) for base, path in files)
    records = [(name.encode(), path.read_bytes()) for name, path in named]
    records += [(name.encode(), version.encode()) for name, version in sorted(libraries.items())]
    return digest(records)


def digest(records: Iterable[Sequence[bytes]]) -> str:
    """12 hex digits of SHA-256 over ``records``, each part framed by its length, so no two
    different sequences of parts hash alike."""
    sha = hashlib.sha256()
    for record in records:
        for part in record:
            sha.update(len(part).to_bytes(8, "little") + part)
    return sha.hexdigest()[:12]
