"""The FreeCAD 1.0 runner's bad input: a root build that fails (no network, full disk) stops with a message
that names the failed step and how to retry, leaves nothing mounted, and leaves no root that a later run
would trust. Each case uses its own cache folder (``CAGD_FREECAD1_CACHE``), never the real one.
"""
import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
RUN = os.path.join(HERE, "run.sh")
MARKER = ".cagd-freecad1-ok"

pytestmark = pytest.mark.skipif(os.geteuid() != 0, reason="the runner needs root (debootstrap, mount, chroot)")


def mounts_under(path):
    with open("/proc/self/mounts") as fh:
        targets = [line.split()[1].replace("\\040", " ") for line in fh]
    return [t for t in targets if t == path or t.startswith(path.rstrip("/") + "/")]


def run_build(cache, extra_env=None, wrap=None, timeout=300):
    env = dict(os.environ, CAGD_FREECAD1_CACHE=str(cache), CAGD_FREECAD1_ONLY="build")
    env.update(extra_env or {})
    cmd = ["bash", RUN] if wrap is None else wrap + ["bash", RUN]
    return subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout)


def assert_nothing_trusted(cache):
    root = cache / "trixie-freecad1"
    assert not (root / MARKER).exists(), "a failed build left a marked root"
    assert not (cache / "trixie-freecad1.partial").exists(), "the half-built root was left behind"
    assert mounts_under(str(cache)) == [], mounts_under(str(cache))


def test_unreachable_mirror_names_the_step_and_the_retry(tmp_path):
    cache = tmp_path / "cache"
    # A root without a marker (an interrupted earlier build) and a leftover .partial: neither is trusted.
    (cache / "trixie-freecad1" / "usr" / "bin").mkdir(parents=True)
    (cache / "trixie-freecad1.partial" / "etc").mkdir(parents=True)
    out = run_build(cache, {"CAGD_FREECAD1_MIRROR": "http://127.0.0.1:9/debian"})
    text = out.stdout + out.stderr
    assert out.returncode == 1, text
    assert "no valid marker" in text
    assert "failed at: debootstrap" in text
    assert "make test-freecad1" in text and "retry" in text
    assert "127.0.0.1:9" in text  # the mirror it tried
    assert not (cache / "trixie-freecad1").exists(), "the unmarked root must be discarded"
    assert_nothing_trusted(cache)


def test_full_disk_is_caught_before_building(tmp_path):
    cache = tmp_path / "small"
    cache.mkdir()
    # A 32 MB disk, in a private mount namespace so the tmpfs never shows on the host.
    wrap = ["unshare", "--mount", "--propagation", "private", "sh", "-c",
            f"mount -t tmpfs -o size=32m cagd-test '{cache}' && exec \"$@\"", "sh"]
    out = run_build(cache, wrap=wrap)
    text = out.stdout + out.stderr
    assert out.returncode == 1, text
    assert "not enough disk space" in text and "MB free" in text
    assert "retry" in text
    assert_nothing_trusted(cache)


def test_disk_filling_up_during_debootstrap(tmp_path):
    cache = tmp_path / "filling"
    cache.mkdir()
    # The free-space check is told to pass, so debootstrap itself runs out of space (or of network, on a
    # machine without one): either way the step is named and nothing is left.
    wrap = ["unshare", "--mount", "--propagation", "private", "sh", "-c",
            f"mount -t tmpfs -o size=24m cagd-test '{cache}' && exec \"$@\"", "sh"]
    out = run_build(cache, {"CAGD_FREECAD1_MIN_FREE_MB": "1"}, wrap=wrap)
    text = out.stdout + out.stderr
    assert out.returncode == 1, text
    assert "failed at: debootstrap" in text
    assert "free space in" in text and "retry" in text
    assert_nothing_trusted(cache)
