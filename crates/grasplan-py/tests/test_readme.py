"""The README's Python examples print what the README says they print."""

import re
import subprocess
import sys

import pytest

from conftest import REPO

EXAMPLE = re.compile(r"```python\n(.*?)```\n\nprints\n\n```text\n(.*?)```", re.S)


def examples():
    return EXAMPLE.findall((REPO / "README.md").read_text())


def test_the_readme_has_python_examples_with_their_output():
    assert len(examples()) >= 2


@pytest.mark.parametrize("code, printed", examples())
def test_a_readme_example_prints_what_the_readme_shows(code, printed):
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, check=True, capture_output=True, text=True
    )
    assert out.stdout == printed
