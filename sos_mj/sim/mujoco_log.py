"""MuJoCo's warnings as records of Python's ``logging``.

MuJoCo's own handler prints each warning's text on standard output and appends it to
``MUJOCO_LOG.TXT`` in the working folder, wherever that is. Our code turns every warning
into its own outcome (the world raises :class:`~sos_mj.sim.world.SimulationDiverged` with
the warnings' names, the particle engine drops or raises on a diverged simulation), so the
text is a detail, logged at INFO under ``sos_mj.sim.mujoco``: ``sos-mj -v`` shows it, and
a command's standard output and the user's folder get nothing from MuJoCo.
"""

from __future__ import annotations

import logging

import mujoco

log = logging.getLogger("sos_mj.sim.mujoco")


def route_warnings() -> None:
    """Send MuJoCo's warnings to :data:`log` from now on, in this process.

    MuJoCo has one warning handler per process, so this is the application's call (the
    CLI's and each campaign worker's), not a library import's. MuJoCo calls it from
    whichever thread warns, ``mujoco.batch``'s and ``mujoco.rollout``'s included.
    """
    mujoco.set_mju_user_warning(_log_warning)


def _log_warning(text: str) -> None:
    log.info("MuJoCo: %s", text)
