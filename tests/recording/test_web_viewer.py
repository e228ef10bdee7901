"""The served web viewer in a real browser: `hydromuscle-testbed run --rerun` records the
buckling demonstration (no archive needed), `hydromuscle-testbed view RUN --web` serves
the pinned web viewer on 127.0.0.1, and headless Chromium (software GL, every host but
127.0.0.1 unresolvable: no CDN, no analytics) opens it and takes a screenshot once the
recording has loaded, then another after playing it for a few seconds. Fails on a blank
canvas or two identical screenshots; the PNGs are kept as artefacts in
target/tmp/web-viewer/ (or $HYDROMUSCLE_ARTEFACTS). Skipped, with the reason printed, only
where Chromium cannot start. $HYDROMUSCLE_WEB_VIEWER_SCENARIO runs another scenario (the
README's picture is this test's second screenshot of scenarios/ch2_lift_4.54kg_vr.toml).
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from browser import Browser, find_chromium  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def _testbed_binary() -> Path:
    exe = Path(os.environ.get("HYDROMUSCLE_TESTBED", ROOT / "target/release/hydromuscle-testbed"))
    if not exe.is_file():
        pytest.fail(f"{exe} not found: build it (cargo build --release -p hydromuscle-testbed)")
    return exe


def free_port_pair() -> int:
    for _ in range(50):
        with socket.socket() as a, socket.socket() as b:
            try:
                a.bind(("127.0.0.1", 0))
                port = a.getsockname()[1]
                b.bind(("127.0.0.1", port + 1))
                return port
            except OSError:
                continue
    raise RuntimeError("no two free neighbouring ports")


def blank(png: Path) -> bool:
    """A canvas of (almost) one colour in the 3D view's area (the left half)."""
    from PIL import Image

    img = Image.open(png).convert("RGB")
    w, h = img.size
    view = img.crop((0, 60, w // 2, h - 40))
    colours = view.getcolors(maxcolors=1 << 20) or []
    return len(colours) < 50


def wait_settled(b: Browser, path: Path, deadline: float) -> bytes:
    """Screenshots every 3 s until two in a row are equal (the recording has loaded)."""
    last = None
    while time.time() < deadline:
        shot = b.screenshot(str(path))
        if shot == last and not blank(path):
            return shot
        last = shot
        time.sleep(3)
    return last


def key(b: Browser, name: str, code: str, key_code: int) -> None:
    for kind in ("keyDown", "keyUp"):
        b.call("Input.dispatchKeyEvent", type=kind, key=name, code=code,
               windowsVirtualKeyCode=key_code)


def test_the_web_viewer_shows_the_recording_at_two_times(tmp_path):
    if find_chromium() is None:
        print("SKIP: no chromium on PATH (scripts/setup.sh installs Debian's chromium)")
        pytest.skip("no chromium on PATH")
    out = Path(os.environ.get("HYDROMUSCLE_ARTEFACTS", ROOT / "target/tmp/web-viewer"))
    out.mkdir(parents=True, exist_ok=True)
    exe = _testbed_binary()
    scenario = Path(os.environ.get("HYDROMUSCLE_WEB_VIEWER_SCENARIO",
                                   ROOT / "scenarios/buckling_demo_constant.toml"))
    subprocess.run(
        [exe, "run", scenario, "--out", tmp_path, "--no-plots", "-q", "--rerun"],
        check=True, capture_output=True,
    )
    run = tmp_path / scenario.stem
    assert (run / "recording.rrd").is_file()
    port = free_port_pair()
    server = subprocess.Popen(
        [exe, "view", run, "--web", "--port", str(port)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True,
    )
    try:
        line = ""
        while "web viewer:" not in line:
            line = server.stdout.readline().decode()
            assert line or server.poll() is None, "view --web ended before serving"
        address = f"http://127.0.0.1:{port}"
        assert address in line, line
        time.sleep(2)
        try:
            b = Browser()
        except (FileNotFoundError, RuntimeError) as e:
            print(f"SKIP: chromium cannot start here: {e}")
            pytest.skip(f"chromium cannot start: {e}")
        try:
            b.goto(f"{address}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{port + 1}%2Fproxy")
            deadline = time.time() + 240
            while time.time() < deadline:
                width = b.evaluate("(document.querySelector('canvas') || {width: 0}).width")
                if width and width >= 1000:
                    break
                time.sleep(1)
            first = wait_settled(b, out / "web_viewer_t0.png", deadline)
            assert not blank(out / "web_viewer_t0.png"), f"blank canvas: {out / 'web_viewer_t0.png'}"
            key(b, " ", "Space", 32)  # play
            time.sleep(4)
            key(b, " ", "Space", 32)  # pause
            time.sleep(2)
            second = b.screenshot(str(out / "web_viewer_t1.png"))
        finally:
            b.close()
        print(f"screenshots: {out / 'web_viewer_t0.png'} {out / 'web_viewer_t1.png'}")
        assert not blank(out / "web_viewer_t1.png"), "blank canvas at the second time"
        assert first != second, "the two screenshots are identical: the time did not move"
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(20)
