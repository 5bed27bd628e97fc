"""The user documentation keeps up with the code: every option of ``dxfturn run`` is in
the guide, every output layer of the default template is in its layer table, and the
README's test command (which CI runs) is unchanged.

The check goes from the code to the guide only: the guide may document options that are
still being merged (marked ``<!-- pending merge -->``).
"""
import re
import tomllib

import pytest

from conftest import REPO
from dxfturn.cli.check import check_cmd
from dxfturn.cli.fillet import fillet_cmd
from dxfturn.cli.run import run_cmd

GUIDE = REPO / "docs" / "guide.md"
README = REPO / "README.md"
TEST_COMMAND = 'pip install ".[test]" && python -m pytest'


@pytest.fixture(scope="module")
def guide():
    return GUIDE.read_text(encoding="utf-8")


def _section(text, heading):
    """The text of a guide section, from its heading to the next one of its level or above."""
    start = text.index(heading)
    level = heading.split(" ", 1)[0]
    rest = text[start + len(heading):]
    ends = [m.start() for m in re.finditer(rf"^#{{1,{len(level)}}} ", rest, flags=re.M)]
    return text[start:start + len(heading) + (ends[0] if ends else len(rest))]


def _option_names(command):
    """Every long option name of a click command (``--network`` and ``--pieces`` both)."""
    return sorted({o for p in command.params for o in (*p.opts, *p.secondary_opts) if o.startswith("--")})


@pytest.mark.parametrize("command, heading", [(run_cmd, "### 4.1 `dxfturn run`"),
                                              (fillet_cmd, "### 4.3 `dxfturn fillet`")])
def test_every_option_is_in_the_guide(guide, command, heading):
    section = _section(guide, heading)
    missing = [o for o in _option_names(command) if f"`{o}" not in section]
    assert not missing, f"options missing from the guide's section {heading!r}: {missing}"


def test_check_options_of_its_own_are_in_the_guide(guide):
    section = _section(guide, "### 4.2 `dxfturn check`")
    own = set(_option_names(check_cmd)) - set(_option_names(run_cmd))
    assert own, "check has an option of its own (--expect)"
    assert all(f"`{o}" in section for o in own)


def test_every_default_layer_is_in_the_layer_table(guide):
    template = tomllib.loads((REPO / "templates" / "layers-default.toml").read_text(encoding="utf-8"))
    section = _section(guide, "### 5.1 Default template")
    rows = {m.group(1): m.group(0) for m in re.finditer(r"^\| `([a-z_]+)` \|.*$", section, flags=re.M)}
    for key, style in template["layers"].items():
        assert key in rows, f"layer key {key} missing from the guide's default layer table"
        name = style["name"].replace("{prefix}", template["prefix"])
        assert f"`{name}`" in rows[key], f"{key}: the table does not give its name {name}"
        assert f"| {style['color']} " in rows[key], f"{key}: the table does not give its colour {style['color']}"
        if "linetype" in style:
            assert style["linetype"] in rows[key], f"{key}: the table does not give its linetype"


def test_readme_test_command_unchanged():
    text = README.read_text(encoding="utf-8")
    assert TEST_COMMAND in text.splitlines(), "CI runs the README's test command: keep it as it is"


def test_readme_links_the_guide_and_its_picture():
    text = README.read_text(encoding="utf-8")
    assert "docs/guide.md" in text
    assert "docs/images/krakow-preview.png" in text


def test_guide_links_point_at_its_own_headings(guide):
    anchors = {re.sub(r"[^a-z0-9 -]", "", h.lower()).replace(" ", "-")
               for h in re.findall(r"^#+ (.+)$", guide, flags=re.M)}
    wanted = set(re.findall(r"\]\(#([^)]+)\)", guide))
    readme = set(re.findall(r"docs/guide\.md#([^)]+)\)", README.read_text(encoding="utf-8")))
    assert not (wanted | readme) - anchors


def test_pending_options_are_marked(guide):
    for line in guide.splitlines():
        if "*(pending)*" in line and line.startswith("| `--"):
            assert "<!-- pending merge -->" in line, line
