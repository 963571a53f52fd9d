"""Shared fixtures: the copo CLI of this build and a tiny trained checkpoint."""

import os
import pathlib
import subprocess

import pytest

import copo

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("COPO_TEST_DATA", REPO / "tests" / "data"))
PUBLISHED = DATA / "published"


def _copo_bin():
    if os.environ.get("COPO_BIN"):
        return pathlib.Path(os.environ["COPO_BIN"])
    # <build>/python/copo/__init__.py -> <build>/bin/copo
    return pathlib.Path(copo.__file__).resolve().parents[2] / "bin" / "copo"


@pytest.fixture(scope="session")
def trained_dir(tmp_path_factory):
    """A results folder from a few-second `copo train` on the Bottleneck."""
    exe = _copo_bin()
    if not exe.exists():
        pytest.skip(f"no copo executable at {exe} (set COPO_BIN)")
    out = tmp_path_factory.mktemp("train") / "run"
    cmd = [str(exe), "train", "--env", "bottleneck", "--algo", "ipo", "--agents", "3",
           "--batch-steps", "64", "--episode-steps", "60", "--steps", "128", "--workers", "1",
           "--no-picture", "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, f"{' '.join(cmd)} failed:\n{r.stdout}\n{r.stderr}"
    return out


THIRD_PARTY = REPO / "tests" / "third_party"


@pytest.fixture(scope="session")
def trained_copo_dir(tmp_path_factory):
    """A results folder from a few-second CoPO `copo train` on the Bottleneck."""
    exe = _copo_bin()
    if not exe.exists():
        pytest.skip(f"no copo executable at {exe} (set COPO_BIN)")
    out = tmp_path_factory.mktemp("train_copo") / "run"
    cmd = [str(exe), "train", "--env", "bottleneck", "--algo", "copo", "--agents", "3",
           "--batch-steps", "64", "--episode-steps", "60", "--steps", "128", "--workers", "1",
           "--no-picture", "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, f"{' '.join(cmd)} failed:\n{r.stdout}\n{r.stderr}"
    return out


def copo_bin():
    return _copo_bin()


@pytest.fixture(scope="session")
def xvfb():
    """An X display of its own (Debian's Xvfb) for windows: its name, e.g. ":3"."""
    import shutil
    exe = shutil.which("Xvfb")
    assert exe, "Xvfb not found: run scripts/install_deps.sh (Debian's xvfb)"
    read, write = os.pipe()
    proc = subprocess.Popen([exe, "-displayfd", str(write), "-screen", "0", "1280x1024x24",
                             "-nolisten", "tcp"], pass_fds=(write,), stderr=subprocess.DEVNULL)
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()
    assert number, "Xvfb did not start"
    yield f":{number}"
    proc.terminate()
    proc.wait(timeout=30)
