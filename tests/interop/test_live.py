"""``--foxglove``: a plain WebSocket client receives the mission's scans.

The Foxglove SDK 0.30 serves ``foxglove.sdk.v1``, the successor of ``foxglove.websocket.v1``
with the same JSON and binary operations used here; the client offers both.
"""

import json
import os
import struct
import subprocess
import sys
import time

import numpy as np
from websockets.sync.client import connect

from sos_mj.interop import messages as msg

SHORT = """<mujoco model="short"><worldbody>
  <geom name="floor" type="plane" size="1.5 1 0.1"/>
  <site name="start" pos="-0.9 0 0"/><site name="goal" pos="0.6 0 0"/>
  <geom name="obstacle_a" type="box" pos="1.2 0 0.3" size="0.1 0.4 0.3"/>
</worldbody></mujoco>"""


def test_a_client_receives_the_scans_live(tmp_path):
    scene = tmp_path / "short.xml"
    scene.write_text(SHORT)
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "sos_mj.cli",
            "run",
            str(scene),
            "--strategy",
            "ugv_alone",
            "--foxglove",
            "--port",
            "0",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=os.environ | {"MUJOCO_GL": "egl"},
    )
    try:
        line = proc.stdout.readline()
        assert line.startswith("streaming to Foxglove at ws://127.0.0.1:"), (
            line + proc.stderr.read()
        )
        url = line.split()[4]
        scans = []
        with connect(
            url, subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"], open_timeout=10
        ) as ws:
            channels = {}
            deadline = time.monotonic() + 20
            while "/ugv/scan" not in channels and time.monotonic() < deadline:
                frame = ws.recv(timeout=10)
                if isinstance(frame, str):
                    op = json.loads(frame)
                    if op["op"] == "advertise":
                        channels |= {c["topic"]: c for c in op["channels"]}
            scan = channels["/ugv/scan"]
            assert scan["encoding"] == "cdr" and scan["schemaName"] == "sensor_msgs/msg/LaserScan"
            assert scan["schemaEncoding"] == "ros2msg"
            ws.send(
                json.dumps(
                    {"op": "subscribe", "subscriptions": [{"id": 7, "channelId": scan["id"]}]}
                )
            )
            while len(scans) < 5 and time.monotonic() < deadline:
                frame = ws.recv(timeout=10)
                if isinstance(frame, bytes) and frame[0] == 0x01:  # message data
                    sub, log_time = struct.unpack_from("<IQ", frame, 1)
                    assert sub == 7
                    scans.append((log_time, msg.deserialize(frame[13:], scan["schemaName"])))
        assert len(scans) == 5
        for log_time, m in scans:
            assert len(m.ranges) == 360 and m.header.frame_id == "ugv/laser"
            assert log_time == m.header.stamp.sec * 10**9 + m.header.stamp.nanosec
        stamps = np.array([t for t, _ in scans]) * 1e-9
        assert np.allclose(np.diff(stamps), 0.1, atol=1e-6)  # consecutive scans at 10 Hz
        assert np.isfinite(scans[-1][1].ranges).any()  # the wall ahead is in range
        assert proc.wait(timeout=60) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert "reached" in proc.stdout.read()
