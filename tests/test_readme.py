"""The README's commands and worked example stay true."""

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
#: The README's long sections, moved into docs/ and linked from it (their records are the README's).
DOCS = sorted((ROOT / "docs").glob("*.md"))


def ci_commands() -> list[str]:
    """The commands .ci/run executes: its lines without comments, blanks or continuation breaks."""
    text = (ROOT / ".ci" / "run").read_text().replace("\\\n", " ")
    lines = (line.split(" #", 1)[0].strip() for line in text.splitlines())
    return [line for line in lines if line and not line.startswith("#")]


def test_quickstart_is_what_ci_runs():
    # CI installs exactly as the quickstart does, runs the main job with the same entry point from
    # the clone's root on the short configuration, then the test command.  Commands are compared
    # whole, on lines that execute (a commented-out line does not count), and in that order.
    block = re.search(r"## Quickstart.*?```bash\n(.*?)```", README, re.S).group(1).strip().splitlines()
    assert len(block) == 2, "the quickstart is two commands"
    install, run = block[0].split(" && ")
    assert run == "sphstudy campaign"
    commands = ci_commands()
    assert install in commands and block[1] in commands
    short = "sphstudy campaign --preset smoke --cases PL4,AL2M4 --accuracy-sweep tiny"
    assert short in commands and f"`{short}`" in README
    assert commands.index(install) < commands.index(short) < commands.index(block[1])
    assert not any(line.startswith("cd ") for line in commands[commands.index(install):]), \
        "the main job must run from the clone's root, as the README's does"
    from sphstudy.cli import build_parser

    assert build_parser().parse_args(run.split()[1:]).command == "campaign"
    assert build_parser().parse_args(short.split()[1:]).command == "campaign"


def test_analysis_worked_example(tmp_path, monkeypatch, capsys):
    if "sphstudy analyze probes.nc" not in README:
        pytest.fail("the README lost its worked example")
    code = re.search(r"#### Worked example.*?```python\n(.*?)```", README, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README worked example", "exec"), {})
    from sphstudy.cli import main

    assert main(["analyze", "probes.nc", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    console = re.search(r"\$ sphstudy analyze probes.nc\n(.*?)```", README, re.S).group(1)
    shown = dict(line.split(None, 1) for line in console.strip().splitlines())
    for key in ("f_peak_hz", "phase_rad", "wave_speed_m_s", "wavelength_m", "pod_f_hz"):
        assert got[key] == pytest.approx(float(shown[key]), rel=1e-5), key
    for key in ("symmetry", "mode"):
        assert got[key] == shown[key].strip()
    # The console shows what the command prints today: its keys in its order, none made up.
    assert list(shown) == [line.split(None, 1)[0] for line in table_lines(got)]


def table_lines(result):
    from sphstudy.analysis.cli import format_table

    return format_table(result).splitlines()


def test_the_readme_links_its_docs_and_each_doc_is_linked():
    links = set(re.findall(r"\]\((docs/[^)#]+)\)", README))
    assert links, "the README links no docs/ page"
    assert all((ROOT / link).is_file() for link in links), links
    assert {f"docs/{path.name}" for path in DOCS} <= links, "a docs/ page the README does not link"


def test_records_the_readme_cites_are_in_the_repository():
    # A record quoted in the README or its docs/ pages must reach a fresh clone: committed, not
    # left in an ignored folder of the session that made it.  Campaign outputs (results/demo,
    # results/smoke) and patterns (<case>, *, {a,b}) are made by the reader's own run, not shipped.
    import subprocess

    text = "\n".join([README] + [path.read_text() for path in DOCS])
    cited = set(re.findall(r"results/[A-Za-z0-9_./<>*{},-]+", text))
    concrete = {path.rstrip("/.") for path in cited
                if not path.startswith(("results/demo/", "results/smoke/")) and path.rstrip("/") != "results"}
    concrete = {path for path in concrete if not re.search(r"[<*{]", path)}
    try:
        tracked = subprocess.run(["git", "ls-files", "results"], cwd=ROOT, capture_output=True, text=True,
                                 check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout: nothing to say about what is committed")
    missing = [path for path in sorted(concrete)
               if path not in tracked and not any(name.startswith(path + "/") for name in tracked)]
    assert not missing, f"the README cites records that are not committed: {missing}"
