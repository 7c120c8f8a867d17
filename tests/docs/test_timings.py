# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""One source of truth for timings: every duration README.md and docs/*.md write (in prose and
in the comments of code blocks) is a wall time of docs/timings.md's table, with the same
number, and every page that writes one links to that table; each row of the table says when,
on which commit and on which machine it was measured."""

import re
from pathlib import Path

from tests.docs.test_links import links

REPO = Path(__file__).resolve().parents[2]
TIMINGS = REPO / "docs" / "timings.md"
PAGES = [REPO / "README.md"] + sorted((REPO / "docs").glob("*.md"))

# A number as the pages write it: 7, 3.15, 5 427 (a space between thousands).
NUMBER = r"(?:\d{1,3}(?: \d{3})+|\d+)(?:\.\d+)?"
SECONDS = {
    "core-hour": 3600,
    "core-hours": 3600,
    "hour": 3600,
    "hours": 3600,
    "h": 3600,
    "minute": 60,
    "minutes": 60,
    "min": 60,
    "second": 1,
    "seconds": 1,
    "s": 1,
    "ms": 1e-3,
    "millisecond": 1e-3,
    "milliseconds": 1e-3,
    "us": 1e-6,
    "µs": 1e-6,
    "microsecond": 1e-6,
    "microseconds": 1e-6,
}
UNIT = "|".join(sorted(map(re.escape, SECONDS), key=len, reverse=True))
# "h" and "s" are also the layers and the teeth ("h = 4", "s = 40"): a unit only when no
# relation follows, and only after a space ("3h" is three times h). A unit may carry one word
# before it ("10 more minutes").
PART = rf"({NUMBER})\s+(?:(?:more|extra|further)\s+)?({UNIT})(?![\w-])(?!\s*[=<>≤≥])"
DURATION = re.compile(rf"(?<![\w.:]){PART}(?:\s+{PART})*")
RANGE_START = re.compile(rf"(?<![\w.])({NUMBER})\s*(?:-|–|\bto|\band|\bor)\s*$")
CLOCK = re.compile(r"(?<![\w.:])(\d{1,2}):([0-5]\d)(?::([0-5]\d))?(?![\w.:])")
WORDS = {
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "twelve": 12,
    "fifteen": 15,
    "twenty": 20,
    "thirty": 30,
    "forty": 40,
    "fifty": 50,
    "sixty": 60,
    "ninety": 90,
}
SPELLED = re.compile(
    rf"\b({'|'.join(WORDS)})\s+(?:more\s+)?(seconds?|minutes?|hours?)\b"
    r"|\bhalf\s+an?\s+(hour|minute)\b"
    r"|\b(?:about|around|roughly|nearly|almost|under|over|within|in|than|takes?|took)"
    r"\s+an?\s+(hour|minute)\b",
    re.I,
)


def seconds(number: str, unit: str) -> float:
    return float(number.replace(" ", "")) * SECONDS[unit.lower()]


def prose(text: str) -> str:
    """What a reader reads as text: the page without inline code, and from code blocks (fenced
    or indented) only their comments ('# ...')."""
    kept, fenced = [], False
    for line in text.splitlines():
        if line.startswith("```"):
            fenced = not fenced
            continue
        if fenced or re.match(r"(    |\t)", line):
            comment = re.search(r"(?:^|\s)#\s(.*)$", line)
            kept.append(comment.group(1) if comment else "")
        else:
            kept.append(re.sub(r"`[^`\n]*`", "", line))
    return "\n".join(kept)


def durations(text: str) -> list:
    """(what is written, seconds) of every duration in the prose of a page: '25 min 58 s',
    '1 h 36 min 28 s', '7.6 s', '34 minutes', '25:58', 'ten seconds', 'about a minute', and
    both ends of a range ('2-5 minutes', '12 and 16 min'). A duration right after '+' is a margin in a formula
    (a timeout 'estimate + 60 s'), not a measurement."""
    text = prose(text)
    found = []
    for m in DURATION.finditer(text):
        if re.search(r"\+\s*$", text[: m.start()]):
            continue
        parts = re.findall(PART, m.group(0))
        found.append((m.group(0), sum(seconds(n, u) for n, u in parts)))
        start = RANGE_START.search(text[: m.start()])
        if start and not re.search(r"[=<>]\s*$", text[: start.start()]):
            found.append((start.group(0) + m.group(0), seconds(start.group(1), parts[0][1])))
    for m in CLOCK.finditer(text):
        a, b, c = m.groups()
        total = int(a) * 3600 + int(b) * 60 + int(c) if c else int(a) * 60 + int(b)
        found.append((m.group(0), float(total)))
    for m in SPELLED.finditer(text):
        number, unit, half, one = m.groups()
        if number:
            value = WORDS[number.lower()] * SECONDS[unit.lower()]
        elif half:
            value = SECONDS[half.lower()] / 2
        else:
            value = SECONDS[one.lower()]
        found.append((m.group(0), float(value)))
    return found


def table(text: str) -> list:
    """The rows of the page's table whose header has a 'wall time' column, as dicts."""
    rows, header = [], None
    for line in text.splitlines():
        if not line.startswith("|"):
            header = None
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = [c.lower() for c in cells]
        elif not set("".join(cells)) <= set("-: "):
            if "wall time" in header:
                rows.append(dict(zip(header, cells)))
    return rows


def measured(text: str) -> list:
    """The wall times of the table, in seconds."""
    return [s for row in table(text) for _, s in durations(row["wall time"])]


def unmeasured(page_text: str, values: list) -> list:
    """The durations of a page that are no wall time of the table."""
    return [w for w, s in durations(page_text) if not any(abs(s - v) <= 1e-9 * v for v in values)]


def links_to_timings(page: Path, timings: Path = TIMINGS) -> bool:
    targets = (t.partition("#")[0] for t in links(page.read_text()))
    return any(t and (page.parent / t).resolve() == timings.resolve() for t in targets)


def test_the_table_dates_and_places_every_measurement():
    rows = table(TIMINGS.read_text())
    assert len(rows) > 20, "docs/timings.md has no table with a 'wall time' column"
    for row in rows:
        what = row["what was timed"]
        assert len(durations(row["wall time"])) == 1, f"{what}: one wall time per row"
        assert re.search(r"\b20\d\d-\d\d-\d\d\b", row["date"]), f"{what}: no date"
        assert re.fullmatch(r"`?[0-9a-f]{7,40}`?", row["commit"]), f"{what}: no commit"
        assert row["machine"], f"{what}: no machine"


def test_every_duration_of_the_pages_is_a_measured_one():
    values = measured(TIMINGS.read_text())
    stray = {
        page.relative_to(REPO).as_posix(): unmeasured(page.read_text(), values) for page in PAGES
    }
    assert {page: found for page, found in stray.items() if found} == {}, (
        "durations that docs/timings.md does not list: quote its rows (the same number, a link "
        "to it), or add the measurement to its table with date, commit and machine"
    )


def test_every_page_with_a_duration_links_to_the_table():
    quoting = [p for p in PAGES if p != TIMINGS and durations(p.read_text())]
    assert quoting, "no page quotes a timing: the pattern finds nothing"
    assert [p.relative_to(REPO).as_posix() for p in quoting if not links_to_timings(p)] == []


def test_the_checks_catch_stray_durations(tmp_path):
    timings = (
        "| what was timed | engine | wall time | date | commit | machine |\n"
        "|---|---|---|---|---|---|\n"
        "| a | kernel | 25 min 58 s | 2026-12-22 | ba343e8 | 2 cores |\n"
        "| b | launcher | 1 h 36 min 28 s | 2026-12-22 | b820d73 | 2 cores |\n"
        "| c | launcher | 3.15 s | 2026-12-22 | 9920908 | 2 cores |\n"
    )
    values = measured(timings)
    assert values == [1558, 5788, 3.15]
    page = (
        "It took 25 min 58 s, or 25:58, and 1 h 36 min 28 s; one point 3.15 s.\n"
        "A stray 25 min 57 s, about half an hour, ten seconds, 10 more minutes, 1:32:27 wall,\n"
        "2-5 minutes, 7.6 s against 24.7 s, 3.7 hours, 2.2 core-hours, 85 us, about a minute.\n"
        "12 and 16 min; 3 or 25 min 58 s.\n"
        "Not timings: s = 40, h = 4, 3h + 2, `12 s` in code, a timeout of estimate + 60 s,\n"
        "s = 20 and 25 min 58 s (no range: s = 20 is the teeth).\n"
        "ten job starts a minute, a second run takes seconds, 1.6 times, 12 600 steps/s.\n"
        "\n"
        "    python3 -m analysis sweep --grid f=0.3:0.7:0.1 s=5,10 --set meta f 0.5 s 10\n"
        "    python3 -m analysis stability      # 19 cases, 4 min\n"
    )
    assert unmeasured(page, values) == [
        "25 min 57 s",
        "10 more minutes",
        "5 minutes",
        "2-5 minutes",
        "7.6 s",
        "24.7 s",
        "3.7 hours",
        "2.2 core-hours",
        "85 us",
        "16 min",
        "12 and 16 min",
        "3 or 25 min 58 s",
        "4 min",
        "1:32:27",
        "half an hour",
        "ten seconds",
        "about a minute",
    ]
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "timings.md").write_text(timings)
    (docs / "linked.md").write_text("It takes [25 min 58 s](timings.md#a).\n")
    (docs / "unlinked.md").write_text("It takes 25 min 58 s.\n")
    linked = [links_to_timings(docs / p, docs / "timings.md") for p in ("linked.md", "unlinked.md")]
    assert linked == [True, False]
