"""rviz on a virtual screen (Xvfb, software OpenGL) and a screenshot of it.

Only the processes started here are stopped here. The screenshot's map pixels are counted in
the central part of the window (the 3D view; the docks are hidden by the shipped config).
"""
import os
import shutil
import subprocess
import time

import numpy as np
from PIL import Image

SCREEN = "1024x768x24"


class ScreenshotError(RuntimeError):
    pass


def _free_display():
    for number in range(90, 140):
        if not os.path.exists("/tmp/.X11-unix/X%d" % number) and not os.path.exists(
                "/tmp/.X%d-lock" % number):
            return number
    raise ScreenshotError("no free X display number in :90-:139")


class VirtualScreen(object):
    """Xvfb on a free display, for as long as the `with` block lasts."""

    def __init__(self):
        self.process = None
        self.display = None

    def __enter__(self):
        if shutil.which("Xvfb") is None:
            raise ScreenshotError("Xvfb is not installed (Debian package xvfb)")
        number = _free_display()
        self.display = ":%d" % number
        self.process = subprocess.Popen(["Xvfb", self.display, "-screen", "0", SCREEN, "-nolisten",
                                         "tcp"], stdout=subprocess.DEVNULL,
                                        stderr=subprocess.DEVNULL)
        deadline = time.time() + 10.0
        while not os.path.exists("/tmp/.X11-unix/X%d" % number):
            if self.process.poll() is not None or time.time() > deadline:
                raise ScreenshotError("Xvfb %s did not start" % self.display)
            time.sleep(0.1)
        return self

    def __exit__(self, *exc):
        _stop(self.process)


def _stop(process, timeout_s=10.0):
    if process is None or process.poll() is not None:
        return
    process.terminate()
    try:
        process.wait(timeout_s)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


def take_screenshot(config, output_png, wait_s=20.0, log_path=None):
    """Starts rviz with `config` (on a virtual screen unless DISPLAY is set), waits for it to
    draw what the running ROS graph publishes, saves the screen as `output_png`."""
    def run(display):
        env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE="1")
        log = open(log_path, "w") if log_path else subprocess.DEVNULL
        rviz = subprocess.Popen(["rviz", "-d", config], env=env, stdout=log,
                                stderr=subprocess.STDOUT)
        try:
            time.sleep(wait_s)
            if rviz.poll() is not None:
                raise ScreenshotError("rviz exited with status %d" % rviz.returncode)
            status = subprocess.call(["import", "-window", "root", output_png], env=env)
            if status != 0 or not os.path.exists(output_png):
                raise ScreenshotError("import could not capture display %s" % display)
        finally:
            _stop(rviz)
            if log_path:
                log.close()

    if os.environ.get("DISPLAY"):
        run(os.environ["DISPLAY"])
    else:
        with VirtualScreen() as screen:
            run(screen.display)


def map_pixel_counts(png, margin=0.15):
    """(white-ish, red-ish) pixel counts in the central part of the screenshot: the map's
    obstacle faces (white, shaded by rviz's light) and frontier faces (red)."""
    rgb = np.asarray(Image.open(png).convert("RGB"), dtype=np.int32)
    h, w = rgb.shape[:2]
    centre = rgb[int(margin * h):int((1 - margin) * h), int(margin * w):int((1 - margin) * w)]
    r, g, b = centre[..., 0], centre[..., 1], centre[..., 2]
    white = (r > 140) & (np.abs(r - g) < 25) & (np.abs(g - b) < 25)
    red = (r > 100) & (g < 0.55 * r) & (b < 0.55 * r)
    return int(white.sum()), int(red.sum())
