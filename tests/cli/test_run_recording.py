"""``langrobot run --record``: the size and the framing of a recording."""

from __future__ import annotations

import imageio.v3 as iio
import pytest

from langrobot.cli.main import main

GOOD = "Pick up green cube and place it on red plane"


@pytest.fixture
def isolated(tmp_path, monkeypatch):
    monkeypatch.delenv("LANGROBOT_REDIS_URL", raising=False)
    monkeypatch.setenv("LANGROBOT_REDIS_DIR", str(tmp_path / "redis"))
    monkeypatch.setenv("LANGROBOT_REDIS_PREFIX", "lrrec:")
    yield tmp_path
    from langrobot.bus.connection import EmbeddedServer

    server = EmbeddedServer(str(tmp_path / "redis"))
    if server.is_running():
        server.shutdown()


def _frames(path):
    return list(iio.imiter(path))


def test_a_recording_is_640_by_480_by_default_and_sized_by_size(isolated, capsys):
    out = isolated / "run.gif"
    assert main(["run", GOOD, "--record", str(out), "--record-fps", "2"]) == 0
    frames = _frames(out)
    assert len(frames) > 5 and frames[0].shape[:2] == (480, 640)
    # the whole arm stays in the picture: nothing light (the arm is light grey against
    # the dark backdrop) ever touches the top edge (the old view cut the arm off there)
    assert max(int((f[:3, :, :3].min(axis=2) > 150).sum()) for f in frames) == 0
    small = isolated / "small.gif"
    assert main(["run", GOOD, "--record", str(small), "--size", "320x240"]) == 0
    assert _frames(small)[0].shape[:2] == (240, 320)


@pytest.mark.parametrize("size", ["big", "641x480", "639x480", "0x0"])
def test_a_bad_size_is_a_usage_error(size, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["run", GOOD, "--record", "x.mp4", "--size", size])
    assert exc.value.code == 2
    assert "--size" in capsys.readouterr().err
