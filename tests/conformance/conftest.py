"""PettingZoo's and Gymnasium's own checks on copo, from their sources vendored unmodified
under tests/third_party/ (neither is a Debian package). Their folders go on sys.path before
copo is imported, so that copo's spaces are gymnasium's (copo/_spaces.py)."""

import pathlib
import sys

THIRD_PARTY = pathlib.Path(__file__).resolve().parents[1] / "third_party"
for pkg in ("pettingzoo-1.24.3", "gymnasium-0.29.1"):
    sys.path.insert(0, str(THIRD_PARTY / pkg))

import gymnasium  # noqa: E402
import pettingzoo  # noqa: E402

assert gymnasium.__version__ == "0.29.1", gymnasium.__file__
assert pettingzoo.__version__ == "1.24.3", pettingzoo.__file__
assert str(THIRD_PARTY) in gymnasium.__file__ and str(THIRD_PARTY) in pettingzoo.__file__

import copo  # noqa: E402,F401
