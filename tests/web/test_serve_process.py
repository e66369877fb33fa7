"""``langrobot serve`` as a process: a signal ends it cleanly (exit 0, the in-process
services stopped, the embedded Redis it started shut down)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest
from web_support import free_port, wait_until_serving

from langrobot.bus.connection import EmbeddedServer


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_stops_serve_and_its_embedded_redis(tmp_path, sig):
    port = free_port()
    env = dict(os.environ)
    env.pop("LANGROBOT_REDIS_URL", None)
    env["LANGROBOT_REDIS_DIR"] = str(tmp_path / "redis")
    proc = subprocess.Popen(
        [sys.executable, "-m", "langrobot", "serve", "--port", str(port)],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    server = EmbeddedServer(str(tmp_path / "redis"))
    try:
        wait_until_serving(f"http://127.0.0.1:{port}", proc)
        assert server.is_running()
        proc.send_signal(sig)
        out, _ = proc.communicate(timeout=30)
        assert proc.returncode == 0, out
        assert not server.is_running()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if server.is_running():
            server.shutdown()
