"""The package's type stubs: mypy --strict passes on docs/python.md's examples (all ```python
blocks of the page, in order, as one file) and on the stubs themselves, and refuses calls the
stubs rule out. Its own CTest (python_docs_typing): a cold mypy takes about ten seconds."""
import os
import pathlib
import re
import subprocess
import sys

import softplan

SOURCE = pathlib.Path(os.environ.get("SOFTPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))

# Each line is a call the stubs must refuse; mypy must report exactly these lines.
WRONG = '''import softplan
scene = softplan.load_scene("scenes/narrow_gap.yaml")
softplan.run(scene, seed="3")
softplan.run(scene, record="everything")
softplan.Simulator(scene).step(2.5)
n: str = softplan.Simulator(scene).node_count
softplan.render(scene, width="640")
softplan.read_nodes(3)
'''


def python_blocks(markdown):
    return re.findall(r"^```python\n(.*?)^```$", markdown, flags=re.M | re.S)


def test_the_docs_examples_and_the_stubs_pass_mypy_strict(tmp_path):
    blocks = python_blocks((SOURCE / "docs" / "python.md").read_text())
    assert len(blocks) >= 5
    examples = tmp_path / "python_md_examples.py"
    examples.write_text("\n".join(blocks))
    wrong = tmp_path / "wrong_calls.py"
    wrong.write_text(WRONG)
    package_root = pathlib.Path(softplan.__file__).parents[1]
    stubs = ("__init__.pyi", "_softplan.pyi", "_errors.py")
    for name in (*stubs, "py.typed"):
        assert (package_root / "softplan" / name).is_file(), name
    env = dict(os.environ, MYPYPATH=str(package_root))
    done = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--cache-dir", os.devnull,
         "--no-error-summary", "--show-error-codes", examples.name, wrong.name,
         *(str(package_root / "softplan" / name) for name in stubs)],
        capture_output=True, text=True, env=env, cwd=tmp_path, check=False)
    assert "No module named mypy" not in done.stderr, "install python3-mypy (scripts/install-deps.sh)"
    report = done.stdout + done.stderr
    errors = [line for line in report.splitlines() if ": error: " in line]
    assert [e for e in errors if not e.startswith(wrong.name + ":")] == [], report
    refused = sorted({int(e.split(":")[1]) for e in errors})
    assert refused == list(range(3, WRONG.count("\n") + 1)), report
