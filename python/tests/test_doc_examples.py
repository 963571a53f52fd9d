"""The Python examples of the README and docs/usage.md run as printed, from the repository
root (where their relative paths point), so that a reader who copies one gets no error."""
import re

import pytest

from conftest import REPO

DOCS = [REPO / "README.md", REPO / "docs" / "usage.md"]


def python_blocks():
    for doc in DOCS:
        for i, code in enumerate(re.findall(r"```python\n(.*?)```", doc.read_text(), re.S)):
            yield pytest.param(code, id=f"{doc.name}-{i}")


@pytest.mark.parametrize("code", list(python_blocks()))
def test_example_runs(code, monkeypatch):
    monkeypatch.chdir(REPO)
    scope = {}
    exec(compile(code, "example", "exec"), scope)
    # The README's example ends on a rendered frame of a finished episode.
    if "frame" in scope:
        assert scope["frame"].ndim == 3 and scope["frame"].shape[2] == 3
        assert str(scope["frame"].dtype) == "uint8"
    if "env" in scope and hasattr(scope["env"], "agents"):
        assert scope["env"].agents == []


def test_docs_have_examples():
    assert len(list(python_blocks())) >= 2
