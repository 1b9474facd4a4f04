"""The documentation's rules: a short README with no development history, no issue numbers in
what a user reads, every scenario key described and listed by the generated reference, the exit
codes' table the code's, one version everywhere."""
import re
import sys

import pytest

from conftest import ROOT

USER_PAGES = [ROOT / "README.md", ROOT / "CHANGELOG.md",
              *[p for p in (ROOT / "docs").rglob("*.md") if "generated" not in p.parts]]


def test_the_readme_fits_on_two_screens():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 150


@pytest.mark.parametrize("page", USER_PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_issue_numbers_in_what_a_user_reads(page):
    text = page.read_text()
    assert not re.search(r"(?<![\w&])#\d+\b|\bissue\s*#?\d+", text, re.I), page


def test_every_scenario_key_is_described_and_in_the_generated_reference(tmp_path, monkeypatch):
    sys.path.insert(0, str(ROOT / "tools"))
    import gen_docs
    from marsis_sim.scenario.model import SCENARIO_SCHEMA
    for key, (meaning, default) in SCENARIO_SCHEMA.items():
        assert meaning.strip() and default.strip(), f"scenario key {key!r} has no description"
    monkeypatch.setattr(gen_docs, "OUT", tmp_path)
    gen_docs.scenario_keys()
    page = (tmp_path / "scenario_keys.md").read_text()
    assert {m for m in re.findall(r"^\| `(\w+)` \|", page, re.M)} == set(SCENARIO_SCHEMA)
    # a key added without a description fails the check above
    monkeypatch.setitem(SCENARIO_SCHEMA, "new_key", ("", ""))
    with pytest.raises(AssertionError):
        for key, (meaning, default) in SCENARIO_SCHEMA.items():
            assert meaning.strip() and default.strip(), key


def test_the_cli_reference_lists_every_command(tmp_path, monkeypatch):
    sys.path.insert(0, str(ROOT / "tools"))
    import gen_docs
    from marsis_sim.cli import build_parser, subcommands
    monkeypatch.setattr(gen_docs, "OUT", tmp_path)
    gen_docs.cli_reference()
    page = (tmp_path / "cli.md").read_text()
    for words, p in subcommands(build_parser()):
        assert f"### `marsis {' '.join(words)}`" in page
        for a in p._actions:
            for opt in a.option_strings:
                assert f"`{opt}" in page or opt in ("-h", "--help"), (words, opt)
    # every argument says what it is when not given (a flag: off; an option: its value or none)
    rows = [r for r in page.splitlines() if r.startswith("| `")]
    assert len(rows) > 80
    empty = [r for r in rows if r.rstrip().endswith("|  |")]
    assert not empty, empty[:3]
    assert "| `--quiet` | no progress lines | off |" in page


def test_the_exit_codes_table_is_the_codes_the_code_returns():
    from marsis_sim.cli.exit_codes import EXIT_CODES
    from marsis_sim.command_gate import RunStopped
    from marsis_sim.sil import harness
    sil = dict(EXIT_CODES["`marsis sil`"])
    assert {harness.PASS, harness.FAIL, harness.CRASHED, harness.STOPPED_ANSWERING, harness.RUN_FAILED} == set(sil)
    assert RunStopped.EXIT_STATUS in dict(EXIT_CODES["the plant node"])
    src = (ROOT / "src/marsis_sim/marsis_sim/nodes/recorder_node.py").read_text()
    assert "self.exit_code = 5" in src and 5 in dict(EXIT_CODES["the recorder node"])


def test_one_version_everywhere():
    import marsis_sim
    v = (ROOT / "VERSION").read_text().strip()
    assert marsis_sim.__version__ == v
    for pkg in ("marsis_sim", "marsis_adcs", "marsis_msgs"):
        assert f"<version>{v}</version>" in (ROOT / "src" / pkg / "package.xml").read_text(), pkg
    assert f"## [{v}]" in (ROOT / "CHANGELOG.md").read_text()
    from conftest import marsis_cli
    r = marsis_cli("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"marsis {v}"
