"""The one place that chooses MuJoCo's OpenGL backend.

MuJoCo reads ``MUJOCO_GL`` when it is first imported, so :func:`choose_backend`
must run before that: the CLI calls it first thing, and so do the tests and the
benchmarks. A backend the user chose (``MUJOCO_GL`` already set) is kept;
otherwise offscreen rendering goes through EGL, which works on a GPU and, with
Mesa's llvmpipe, on a machine without one.
"""

from __future__ import annotations

import os

BACKEND = "egl"  # headless offscreen rendering, GPU or software


def choose_backend() -> str:
    """Set ``MUJOCO_GL`` to :data:`BACKEND` unless the user chose one; the backend in force."""
    return os.environ.setdefault("MUJOCO_GL", BACKEND)
