"""Ctrl-C stops a long plan: the call raises KeyboardInterrupt instead of running on."""

import subprocess
import sys
import textwrap

from conftest import EXAMPLES


def test_ctrl_c_cancels_a_long_plan(tmp_path):
    # The bulb on a grid of 101 × 100 × 80 = 808,000 placements: over 20 s of planning on
    # the project's machine (dev build, two threads).
    text = (EXAMPLES / "bulb.toml").read_text()
    for old, new in [("step = 22.5", "step = 0.9"), ("step = 45", "step = 3.6"),
                     ("step = 15", "step = 1.5")]:
        assert old in text
        text = text.replace(old, new, 1)
    (tmp_path / "hands").symlink_to(EXAMPLES / "hands")
    scene = tmp_path / "fine.toml"
    scene.write_text(text)
    script = textwrap.dedent(
        f"""
        import os, signal, threading
        import grasplan
        # Python's own Ctrl-C handler, whatever this process inherited (a parent that
        # ignores SIGINT, as Ray leaves the test process, passes that on).
        signal.signal(signal.SIGINT, signal.default_int_handler)
        threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT)).start()
        try:
            grasplan.plan_scene({str(scene)!r}, threads=2)
        except KeyboardInterrupt:
            print("interrupted")
        """
    )
    # If the plan did not stop, it would run past the timeout, which fails the test.
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=15
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "interrupted"
