# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The documentation against the repository: every relative link and image of README.md and
docs/*.md resolves (file and #anchor), each style's page lists exactly the keywords its C++
parser accepts and the integer ranges it checks, and docs/deck.md lists every deck variable
with the default and range of inputs/parameters.lmp."""

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PAGES = [REPO / "README.md"] + sorted((REPO / "docs").glob("*.md"))

# doc page -> the C++ class whose argument parsing it documents
STYLE_PAGES = {
    "pair_gran_lj.md": "PairGranLJ",
    "fix_flow_strata.md": "FixFlowStrata",
    "fix_flow_field.md": "FixFlowField",
    "fix_vibrate.md": "FixVibrate",
    "fix_base_contact.md": "FixBaseContact",
    "fix_nve_disc.md": "FixNVEDisc",
    "fix_wall_cell.md": "FixWallCell",
    "check_variable.md": "CheckVariable",
}


def strip_code(text: str) -> str:
    """Markdown without code: fenced blocks, indented blocks and inline code spans."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.M | re.S)
    text = "\n".join("" if re.match(r"(    |\t)", line) else line for line in text.splitlines())
    return re.sub(r"`[^`\n]*`", "", text)


def links(text: str) -> list:
    """Targets of [text](target) and ![alt](target), outside code."""
    return re.findall(r"!?\[[^\]]*\]\(([^)\s]+)\)", strip_code(text))


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation but - and _ dropped, spaces to -."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def anchors(text: str) -> set:
    """Anchors a page offers: its headings (with GitHub's -1, -2 for repeats) and <a id>."""
    found, seen = set(), {}
    for heading in re.findall(r"^#{1,6} +(.+?) *#*$", strip_code(text), flags=re.M):
        base = slug(heading)
        n = seen.get(base, 0)
        found.add(base if n == 0 else f"{base}-{n}")
        seen[base] = n + 1
    found.update(re.findall(r'<a id="([^"]+)"', text))
    return found


def broken_links(page: Path, repo: Path = REPO) -> list:
    """Relative links of page whose file (inside repo) or #anchor does not exist."""
    text = page.read_text()
    bad = []
    for target in links(text):
        if re.match(r"[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        try:
            rel = dest.relative_to(repo).as_posix()
        except ValueError:
            bad.append(f"{target} (outside the repository)")
            continue
        if not dest.exists():
            bad.append(f"{target} (no file {rel})")
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest.read_text()):
            bad.append(f"{target} (no anchor #{anchor} in {rel})")
    return bad


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_relative_links_and_images_resolve(page):
    assert broken_links(page) == []


def test_every_page_is_on_the_map():
    index = (REPO / "docs" / "index.md").read_text()
    listed = {Path(t.partition("#")[0]).name for t in links(index)}
    unlisted = [p.name for p in PAGES[1:] if p.name != "index.md" and p.name not in listed]
    assert unlisted == [], "docs/index.md does not link these pages"


# --- style keywords -------------------------------------------------------------------------


def cpp_keywords(source: str) -> set:
    """The words a parser compares a keyword argument with: key == "x", kind != "x",
    std::string(arg[k]) != "x", strcmp(arg[k], "x"), or the words of a KEYS[] = {...} table it
    looks a keyword up in."""
    compared = re.findall(
        r'(?:\bkey|\bkind|std::string\(arg\[[^\]]*\]\))\s*[!=]=\s*"(\w+)"', source
    )
    compared += re.findall(r'strcmp\(\s*arg\[[^\]]*\]\s*,\s*"(\w+)"\s*\)', source)
    for table in re.findall(r"\bKEYS\[\]\s*=\s*\{([^}]*)\}", source):
        compared += re.findall(r'"(\w+)"', table)
    return set(compared)


def page_keywords(text: str) -> set:
    """The backquoted words of the Syntax section's '* keyword = ...' and '* kind = ...' lines."""
    syntax = re.search(r"^## Syntax\n(.*?)(?=^## )", text, flags=re.M | re.S)
    assert syntax, "the page has no Syntax section"
    lines = re.findall(r"^\* (?:keyword|kind) = (.*)$", syntax.group(1), flags=re.M)
    return set(re.findall(r"`(\w+)`", " ".join(lines)))


def class_source(cls: str) -> str:
    """The plugin source file that defines the methods of class cls."""
    defines = re.compile(rf"^[^\s/].*\b{cls}::", re.M)  # a definition starts its line
    files = [f for f in sorted((REPO / "plugin").glob("*.cpp")) if defines.search(f.read_text())]
    assert files, f"no plugin/*.cpp defines {cls}"
    return "".join(f.read_text() for f in files)


@pytest.mark.parametrize("page, cls", sorted(STYLE_PAGES.items()))
def test_style_page_lists_exactly_the_parsed_keywords(page, cls):
    accepted = cpp_keywords(class_source(cls))
    documented = page_keywords((REPO / "docs" / page).read_text())
    assert accepted, f"found no keyword comparison in the source of {cls}"
    assert documented == accepted, (
        f"docs/{page}: documented but not parsed {sorted(documented - accepted)}, "
        f"parsed but not documented {sorted(accepted - documented)}"
    )


def integer_ranges(source: str) -> dict:
    """name -> "[lo, hi]" of the integer_arg(error, CMD, "name ...", text, lo, hi) calls with
    literal bounds."""
    call = r'integer_arg\(\s*error,\s*\w+,\s*"(\w+)[^"]*",\s*[^,]+,'
    literal = call + r"\s*(-?\d+)L?,\s*(-?\d+)L?\s*\)"
    calls = re.findall(literal, source)
    return {name: f"[{lo}, {hi}]" for name, lo, hi in calls}


@pytest.mark.parametrize("page, cls", sorted(STYLE_PAGES.items()))
def test_style_page_states_the_integer_ranges(page, cls):
    syntax = (REPO / "docs" / page).read_text().split("## Examples")[0]
    for name, bounds in integer_ranges(class_source(cls)).items():
        line = re.search(rf"^\s*\*? ?{name}( value)? = .*$", syntax, flags=re.M)
        message = f"docs/{page}: {name} must be an integer in {bounds}"
        assert line and bounds in line.group(0), message


# --- deck variables -------------------------------------------------------------------------


def deck_variables(text: str) -> dict:
    """name -> (default, rule) of the index variables of parameters.lmp and its top-level
    check_variable commands (rule None where no unconditional check names the variable)."""
    defaults = dict(re.findall(r"^variable\s+(\w+)\s+index\s+(\S+)", text, flags=re.M))
    joined = re.sub(r"&[ \t]*\n", " ", text)
    rules = {}
    for line in joined.splitlines():
        words = line.split("#")[0].split()
        if not words or words[0] != "check_variable":
            continue
        k = 2 if len(words) > 1 and words[1] == "warn" else 1
        while k + 1 < len(words):
            name, kind = words[k], words[k + 1]
            has_rule = kind not in ("path", "file", "directory")
            rules.setdefault(name, f"{kind} {words[k + 2]}" if has_rule else kind)
            k += 3 if has_rule else 2
            if k + 1 < len(words) and words[k] == "from":
                k += 2  # the variables a derived value comes from
            if k < len(words) and words[k] == "because":
                break  # a quoted reason follows: the deck checks one variable per such line
    return {name: (value, rules.get(name)) for name, value in defaults.items()}


def table_rows(text: str) -> dict:
    """name -> (default, allowed) from the rows '| symbol | `name` | default | allowed | ... |'."""
    rows = {}
    for cells in (line.split("|")[1:-1] for line in text.splitlines() if line.startswith("|")):
        if len(cells) >= 4:
            name = re.fullmatch(r"\s*`(\w+)`\s*", cells[1])
            if name:
                rows[name.group(1)] = (cells[2].strip(), cells[3].strip())
    return rows


def deck_table_differences(parameters: str, deck_page: str) -> list:
    variables, rows = deck_variables(parameters), table_rows(deck_page)
    diffs = [f"{n} is not in the table" for n in variables if n not in rows]
    diffs += [f"{n} is not a deck variable" for n in rows if n not in variables]
    for name, (default, rule) in variables.items():
        if name in rows:
            if rows[name][0] != default:
                diffs.append(f"{name}: default {rows[name][0]!r}, the deck has {default!r}")
            if rule and rule not in rows[name][1]:
                diffs.append(f"{name}: allowed {rows[name][1]!r}, the deck checks {rule!r}")
    return diffs


def test_deck_page_has_every_variable_with_its_default_and_range():
    parameters = (REPO / "inputs" / "parameters.lmp").read_text()
    assert len(deck_variables(parameters)) > 30, "parameters.lmp was not parsed"
    assert deck_table_differences(parameters, (REPO / "docs" / "deck.md").read_text()) == []


def test_deck_page_lists_every_input_file():
    listed = set(
        re.findall(r"^\| `inputs/([^`]+)` \|", (REPO / "docs" / "deck.md").read_text(), re.M)
    )
    files = {f.name for f in (REPO / "inputs").iterdir() if f.is_file()}
    assert sorted(files - listed) == [], "docs/deck.md's Files table misses these inputs/ files"


# --- the checks can fail ----------------------------------------------------------------------


def test_checks_catch_broken_links_missing_keywords_and_wrong_defaults(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "there.md").write_text("# A heading\n")
    page = tmp_path / "README.md"
    page.write_text(
        "[ok](docs/there.md#a-heading) [gone](docs/gone.md) ![img](docs/x.png)\n"
        "[bad anchor](docs/there.md#nowhere) `[in code](docs/nope.md)`\n"
    )
    assert broken_links(page, repo=tmp_path) == [
        "docs/gone.md (no file docs/gone.md)",
        "docs/x.png (no file docs/x.png)",
        "docs/there.md#nowhere (no anchor #nowhere in docs/there.md)",
    ]

    source = 'if (key == "arms") {} else if (key == "step_limit") {}'
    page_text = "## Syntax\n\n* keyword = `arms` or `overlap_limit`\n\n## Examples\n"
    assert cpp_keywords(source) == {"arms", "step_limit"}
    assert page_keywords(page_text) == {"arms", "overlap_limit"}
    assert integer_ranges('integer_arg(error, CMD, "blocks", value, 1, 100000L);') == {
        "blocks": "[1, 100000]"
    }

    parameters = (
        "variable f index 0.5\nvariable s index 20\ncheck_variable f real (0,inf) &\n"
        "  s int [1,100000]\n"
    )
    deck_page = "| f | `f` | 0.5 | real (0,inf) | x |\n| s | `s` | 10 | int [1,100] | y |\n"
    assert deck_table_differences(parameters, deck_page) == [
        "s: default '10', the deck has '20'",
        "s: allowed 'int [1,100]', the deck checks 'int [1,100000]'",
    ]
