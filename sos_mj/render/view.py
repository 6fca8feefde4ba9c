"""``sos-mj view``: a live view of a scenario's world, or of a running mission, in MuJoCo Studio.

MuJoCo 4 ships MuJoCo Studio (``mujoco.studio``): a desktop viewer, and a web
viewer for headless machines that serves the page, the model and the state
stream through one HTTP port, rendering in the browser. :class:`LiveView`
launches one on the composed world (both robots, mud and water shown: the
terrain geom group is switched on in its render options) and pushes the
simulation state to it on :meth:`LiveView.sync`.

The web viewer binds 127.0.0.1 unless another host is asked for (Studio itself
binds every interface and has no authentication). The desktop viewer is used
where a display exists (``DISPLAY`` or ``WAYLAND_DISPLAY``) unless the web one
is asked for.

:func:`view` shows the world standing (no mission), or with ``strategy`` runs
the mission while the viewer follows it at real time at most (a mission slower
than real time is shown as fast as it runs), then keeps showing its last state
until ``seconds`` have passed or Ctrl-C.
"""

from __future__ import annotations

import dataclasses
import logging
import os
import socket
import threading
import time
from pathlib import Path

log = logging.getLogger(__name__)

DEFAULT_HOST = "127.0.0.1"


class ViewError(RuntimeError):
    """The viewer could not start (port taken, host unknown); the message is one line."""


@dataclasses.dataclass(frozen=True)
class ViewOptions:
    """host, port: where the web viewer listens (port 0: the first free one from 8080);
    web: True for the web viewer, False for the desktop one, None to choose by display;
    rate: state pushes per second; seconds: how long to keep showing (None: until Ctrl-C)."""

    host: str = DEFAULT_HOST
    port: int = 0
    web: bool | None = None
    rate: float = 30.0
    seconds: float | None = None
    title: str = "sos-mj"

    def __post_init__(self) -> None:
        if not 0 <= self.port <= 65535:
            raise ValueError(f"port must lie in 0..65535, got {self.port}")
        if not self.rate > 0:
            raise ValueError(f"rate must be positive, got {self.rate}")

    @property
    def use_web(self) -> bool:
        if self.web is not None:
            return self.web
        return not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def check_port(host: str, port: int) -> None:
    """Raise :class:`ViewError` when ``port`` cannot be bound on ``host`` (0 always can)."""
    if port == 0:
        return
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except OSError as err:
        raise ViewError(f"cannot listen on {host}: {err.strerror or err}") from None
    family, _, _, _, address = infos[0]
    with socket.socket(family, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind(address)
        except OSError as err:
            raise ViewError(f"cannot listen on {host}:{port}: {err.strerror or err}") from None


class LiveView:
    """A MuJoCo Studio viewer of ``model``, fed the state of ``data`` on :meth:`sync`.

    ``camera``: the viewer's starting ``mjvCamera`` (None: Studio's own).
    """

    def __init__(self, model, data, options: ViewOptions = ViewOptions(), camera=None):
        from mujoco.studio import viewer_protocol

        self.options, self.model, self.data = options, model, data
        self._camera = camera
        self.url: str | None = None
        config = viewer_protocol.ViewerConfig(
            title=options.title, gfx="web" if options.use_web else "", http_port=options.port
        )
        if options.use_web:
            check_port(options.host, options.port)
            self._handle = self._launch_web(config)
        else:
            self._handle = self._launch_desktop(config)
        self._handle.set_model(model, data=data)
        self._last = 0.0

    def _launch_web(self, config):
        from mujoco.studio import launch_thread, viewer_protocol, web_viewer
        from mujoco.studio.web import web_server

        from sos_mj.render.video import scene_option

        host, ready, box = self.options.host, threading.Event(), {}
        bind = web_server.bind_public_socket

        def target(endpoint) -> None:
            # Studio binds "::" (every interface) and prints that address: bind ``host``
            # instead, and say where ourselves.
            web_server.bind_public_socket = lambda _host, port=0: bind(host, port)
            banner = web_viewer._print_url_banner
            web_viewer._print_url_banner = lambda *_: None
            try:
                viewer = web_viewer.WebViewer(
                    config, endpoint, camera=self._camera, vis_options=scene_option()
                )
                box["port"] = viewer.port
            except BaseException as err:
                box["error"] = err
                raise
            finally:
                web_server.bind_public_socket = bind
                web_viewer._print_url_banner = banner
                ready.set()
            viewer_protocol.run_viewer_loop(viewer)

        handle = launch_thread.launch_thread(target)
        ready.wait(30.0)
        if "port" not in box:
            handle.close()
            reason = " ".join(str(box.get("error", "no answer in 30 s")).split())
            raise ViewError(f"the web viewer did not start: {reason}")
        shown = f"[{host}]" if ":" in host else host
        self.url = f"http://{shown}:{box['port']}/"
        return handle

    def _launch_desktop(self, config):
        from mujoco.studio import launch_thread, native_viewer, viewer_protocol

        from sos_mj.render.video import scene_option

        def target(endpoint) -> None:
            viewer = native_viewer.NativeViewer(
                config, endpoint, camera=self._camera, vis_options=scene_option()
            )
            viewer_protocol.run_viewer_loop(viewer)

        return launch_thread.launch_thread(target)

    def is_running(self) -> bool:
        return self._handle.is_running()

    def sync(self) -> None:
        """Push the current state to the viewer."""
        self._handle.sync(self.model, self.data)
        self._last = time.perf_counter()

    def serve(self, seconds: float | None) -> None:
        """Keep pushing the (unchanging) state for ``seconds`` (None: until the viewer closes)."""
        end = None if seconds is None else time.perf_counter() + seconds
        period = 1.0 / self.options.rate
        while self.is_running() and (end is None or time.perf_counter() < end):
            self.sync()
            time.sleep(period)

    def close(self) -> None:
        self._handle.close()


class MissionView:
    """A mission observer that shows the mission live: state pushed every 1 / rate simulated
    seconds, paced to real time at most. It only reads the state."""

    def __init__(self, options: ViewOptions = ViewOptions(), announce=None):
        self.options, self.announce = options, announce
        self.view: LiveView | None = None
        self._next = 0.0
        self._wall0 = 0.0

    def start(self, run) -> None:
        """``run``: the :class:`~sos_mj.mission.runner.MissionRun` to show."""
        camera = _overview_camera(run.world.info)
        self.view = LiveView(run.world.model, run.world.data, self.options, camera)
        if self.announce is not None:
            self.announce(self.view)
        self._wall0 = time.perf_counter()
        self.view.sync()

    def __call__(self, world) -> None:
        if world.time + 1e-9 < self._next:
            return
        self._next = world.time + 1.0 / self.options.rate
        ahead = world.time - (time.perf_counter() - self._wall0)
        if ahead > 0:
            time.sleep(ahead)
        self.view.sync()


def view(
    path: str | Path,
    strategy: str | None = None,
    seed: int = 0,
    options: ViewOptions = ViewOptions(),
    announce=None,
):
    """Show the scenario's world (or a mission of ``strategy`` on it) live; returns the
    mission's result, or None without a strategy. ``announce(view)`` hears the viewer
    once it is up (its ``url`` for the web viewer)."""
    if strategy is None:
        from sos_mj.sim.world import World

        world = World.from_file(path)
        live = LiveView(world.model, world.data, options, _overview_camera(world.info))
        try:
            if announce is not None:
                announce(live)
            live.serve(options.seconds)
        finally:
            live.close()
        return None
    from sos_mj.experiments.run import run_mission

    watcher = MissionView(options, announce)
    try:
        result = run_mission(path, strategy, seed, observer=watcher)
        if watcher.view is not None:
            watcher.view.serve(options.seconds)
    finally:
        if watcher.view is not None:
            watcher.view.close()
    return result


def _overview_camera(info):
    """The preview's perspective camera: the whole arena from the south."""
    from sos_mj.render.preview import perspective_camera

    return perspective_camera(info)
