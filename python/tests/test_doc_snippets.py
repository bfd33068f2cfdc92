"""Every Python block of README.md and docs/*.md runs (tests/docs/snippets.py extracts
them with their hidden setup), each as a script of its own in a fresh directory, so
that the documentation cannot drift from the module."""
import importlib.util
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("snippets", ROOT / "tests" / "docs" / "snippets.py")
snippets = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(snippets)

BLOCKS = snippets.snippets("python")
PREAMBLE = ("import pathlib\nimport numpy as np\nimport tframe\n"
            f"DATA = pathlib.Path({str(ROOT / 'tests' / 'data')!r})\n"
            f"if not pathlib.Path('tests').exists():\n"
            f"    pathlib.Path('tests').symlink_to({str(ROOT / 'tests')!r})\n"
            f"DATA_BUNNY = pathlib.Path({str(ROOT / 'examples' / 'data' / 'bunny.ply')!r})\n")


def test_every_page_was_read():
    assert len(BLOCKS) >= 7, [b.name for b in BLOCKS]


@pytest.mark.parametrize("block", BLOCKS, ids=[b.name for b in BLOCKS])
def test_python_block_runs(block, tmp_path):
    setup = block.setup.replace('DATA / "bunny.ply"', "DATA_BUNNY")
    script = tmp_path / "snippet.py"
    script.write_text(PREAMBLE + setup + block.code, encoding="utf-8")
    env = dict(os.environ)
    r = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, f"{block.name}:\n{r.stdout}\n{r.stderr}"
