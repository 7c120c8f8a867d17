# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The check_variable command (docs/check_variable.md): every rule (int and real in closed, open
and infinite ranges, decimal only; choice, path, file, directory, the -var names of the command
line) lets its valid values through and stops the deck on any other with a non-zero exit and an
ERROR naming the variable, its value and what is allowed, before the next command runs; 'from'
names the variables a derived value comes from, 'because' puts the reason in the message, 'warn'
turns a failed number or choice rule into a warning and the deck goes on; a malformed check stops
naming what is wrong. The values come with -var, as a deck's do. A file the deck writes next
passes 'output' when it can be opened for writing, and stops the deck [io_error] otherwise (the
scene's base data file too). A file the deck wrote passes 'lines N' when whole; cut short (a full
disk) it stops the deck [io_error], naming it, and is removed, serial and on 2 ranks on every
host."""

import pytest

from analysis import engines
from tests.support import hosts, scene
from tests.support.decks import LOAD_STYLES

AFTER = "AFTER THE CHECKS"


def deck(*checks):
    """The styles loaded, the check_variable lines, then a line that shows the deck went on."""
    return LOAD_STYLES + "".join(f"{c}\n" for c in checks) + f'print "{AFTER}"\n'


def passes(res):
    """The deck ran past its checks to its end."""
    assert res.returncode == 0, res.output[-1500:]
    assert AFTER in res.stdout
    assert not any(
        l.startswith(("ERROR", "WARNING: Deck variable")) for l in res.output.splitlines()
    )


def refused(res) -> str:
    """The deck stopped at a check: non-zero exit, nothing after it ran. Returns the ERROR line."""
    assert res.returncode != 0, res.output[-1500:]
    assert AFTER not in res.stdout
    errors = [l for l in res.output.splitlines() if l.startswith("ERROR")]
    assert errors, res.output[-1500:]
    return errors[0]


def must(kind, allowed):
    """The end of the message of a failed int or real rule."""
    return f"it must be {'an integer' if kind == 'int' else 'a finite number'} in {allowed}"


# (rule, values that pass, values that fail, the allowed range as the message writes it)
NUMBER_RULES = {
    "int closed": ("int [1,100]", ["1", "50", "100"], ["0", "101", "-3", "2.5"], "[1, 100]"),
    "int open": ("int (0,10)", ["1", "9"], ["0", "10"], "(0, 10)"),
    "int to inf": ("int [0,inf)", ["0", "2000000000"], ["-1"], "[0, inf)"),
    "int words": ("int [1,100]", [], ["abc", "nan", "inf", "5x"], "[1, 100]"),
    # decimal digits only, with an optional sign: no hexadecimal, fraction, exponent or separator
    "int decimal": (
        "int [1,100]",
        ["+5", "007"],
        ["0x10", "2.0", "4.0", "2e1", "1_000", " 5", "5 ", "1e400"],
        "[1, 100]",
    ),
    "real closed": ("real [0,1]", ["0", "0.5", "1"], ["-0.001", "1.001"], "[0, 1]"),
    "real half open": ("real (0,1]", ["0.000001", "1"], ["0", "-1"], "(0, 1]"),
    "real right open": ("real [0,1)", ["0", "0.999999"], ["1"], "[0, 1)"),
    "real to inf": ("real (0,inf)", ["0.25", "1000000000000"], ["0", "-0.5", "inf"], "(0, inf)"),
    "real from -inf": ("real (-inf,0]", ["-1000000000000", "0"], ["0.1", "-inf"], "(-inf, 0]"),
    "real words": ("real (-inf,inf)", ["-2.5", "7"], ["nan", "abc", "1.5.2"], "(-inf, inf)"),
    "real decimal": (
        "real (-inf,inf)",
        ["2e1", ".5", "5.", "-1E-3"],
        ["0x10", "0x1p3", "1_000", "1e400", "e5", "1e"],
        "(-inf, inf)",
    ),
}
FAILING = [(r, v) for r, (_, _, bad, _) in NUMBER_RULES.items() for v in bad]


def each(rule, values):
    """One deck run checking every value (x0, x1, ...) against the rule: the variables, and the
    line that checks them all."""
    variables = {f"x{k}": v for k, v in enumerate(values)}
    return variables, "check_variable " + " ".join(f"{name} {rule}" for name in variables)


@pytest.mark.parametrize("rule", [r for r, (_, ok, _, _) in NUMBER_RULES.items() if ok])
def test_numbers_in_their_range_pass(lammps, rule):
    text, good, _, _ = NUMBER_RULES[rule]
    variables, line = each(text, good)
    passes(lammps(deck(line), variables=variables))


@pytest.mark.parametrize("rule, value", FAILING, ids=[f"{r}: {v}" for r, v in FAILING])
def test_number_outside_its_range_stops_naming_it(lammps, rule, value):
    text, _, _, allowed = NUMBER_RULES[rule]
    error = refused(lammps(deck(f"check_variable x {text}"), variables={"x": value}))
    kind = text.split()[0]
    assert f"Deck variable: x = {value} is not allowed; {must(kind, allowed)}" in error, error


def test_choice_passes_its_words(lammps):
    variables, line = each("choice yes,no,maybe", ["yes", "no", "maybe"])
    passes(lammps(deck(line), variables=variables))


@pytest.mark.parametrize("value", ["ye", "YES", "yes_no", "perhaps"])
def test_choice_stops_on_any_other_word(lammps, value):
    error = refused(lammps(deck("check_variable x choice yes,no,maybe"), variables={"x": value}))
    assert f"x = {value} is not allowed; it must be one of yes,no,maybe" in error, error


def test_path_passes_words_lammps_can_take(lammps):
    variables, line = each("path", ["runs/a", "/abs/path/out.1", "../up", "a-b_c.d"])
    passes(lammps(deck(line), variables=variables))


@pytest.mark.parametrize(
    "value", ["x y", "tab\there", 'q"uote', "q'uote", "a$b", "a&b", "a#b", "{a}"]
)
def test_path_stops_on_words_lammps_would_split_or_substitute(lammps, value):
    error = refused(lammps(deck("check_variable p path"), variables={"p": value}))
    assert f"p = '{value}' is not allowed; it must be a path without spaces" in error, error


def test_file_passes_a_readable_file(lammps, tmp_path):
    (tmp_path / "state.restart").write_text("data\n")
    passes(lammps(deck("check_variable f file"), variables={"f": tmp_path / "state.restart"}))


def test_file_stops_on_a_missing_file(lammps, tmp_path):
    missing = tmp_path / "none.restart"
    error = refused(lammps(deck("check_variable f file"), variables={"f": missing}))
    assert f"f = {missing} is not allowed; it must name a readable file: " in error, error
    assert "No such file or directory" in error, error


def test_file_stops_on_a_directory(lammps, tmp_path):
    """fopen takes a directory on Linux: the file rule must not (read_restart then fails without
    naming it)."""
    error = refused(lammps(deck("check_variable f file"), variables={"f": tmp_path}))
    assert f"f = {tmp_path} is not allowed; it must name a readable file: it is a directory" in (
        error
    ), error


def test_file_is_checked_as_a_path_first(lammps, tmp_path):
    spaced = tmp_path / "a b.restart"
    spaced.write_text("data\n")
    error = refused(lammps(deck("check_variable f file"), variables={"f": spaced}))
    assert f"f = '{spaced}' is not allowed; it must be a path without spaces" in error, error


def test_directory_is_made_with_its_parents(lammps, tmp_path):
    out = tmp_path / "a" / "b" / "c"
    passes(lammps(deck("check_variable out directory"), variables={"out": out}))
    assert out.is_dir()


def test_directory_passes_an_existing_one(lammps, tmp_path):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "kept.txt").write_text("kept\n")
    passes(lammps(deck("check_variable out directory"), variables={"out": tmp_path / "out"}))
    assert (tmp_path / "out" / "kept.txt").read_text() == "kept\n"


@pytest.mark.parametrize("where", ["file", "file/sub"], ids=["a file", "under a file"])
def test_directory_stops_where_none_can_be(lammps, tmp_path, where):
    (tmp_path / "file").write_text("a file\n")
    out = tmp_path / where
    error = refused(lammps(deck("check_variable out directory"), variables={"out": out}))
    assert f"out = {out} is not allowed; it must be a directory for the outputs" in error, error
    assert "not a directory" in error.lower(), error
    assert (tmp_path / "file").read_text() == "a file\n"


def test_directory_is_checked_as_a_path_first(lammps, tmp_path):
    out = tmp_path / "x y"
    error = refused(lammps(deck("check_variable out directory"), variables={"out": out}))
    assert f"out = '{out}' is not allowed; it must be a path without spaces" in error, error
    assert not out.exists()


def test_several_checks_on_one_line_stop_at_the_first_that_fails(lammps):
    line = "check_variable a int [1,10] b real (0,1) c choice on,off"
    passes(lammps(deck(line), variables={"a": "3", "b": "0.5", "c": "on"}))
    error = refused(lammps(deck(line), name="bad", variables={"a": "3", "b": "2", "c": "up"}))
    assert "b = 2 is not allowed" in error and " c = " not in error, error


@pytest.mark.parametrize(
    "check, value, message",
    [
        ("x real (0,inf)", "-1", "x = -1 is not allowed (a length); it must be a finite number"),
        ("x int [1,9]", "0", "x = 0 is not allowed (a length); it must be an integer in [1, 9]"),
        ("x choice a,b", "c", "x = c is not allowed (a length); it must be one of a,b"),
        ("x path", "a b", "x = 'a b' is not allowed (a length); it must be a path without spaces"),
        ("x file", "nothing.here", "x = nothing.here is not allowed (a length); it must name"),
    ],
    ids=["real", "int", "choice", "path", "file"],
)
def test_because_puts_the_reason_in_the_message(lammps, check, value, message):
    error = refused(
        lammps(deck(f"check_variable {check} because 'a length'"), variables={"x": value})
    )
    assert message in error, error


def test_because_on_one_check_of_several(lammps):
    line = "check_variable a int [1,10] because 'teeth' b real (0,1)"
    error = refused(lammps(deck(line), variables={"a": "3", "b": "5"}))
    assert "b = 5 is not allowed; it must be" in error and "(teeth)" not in error, error


@pytest.mark.parametrize(
    "check, value, should",
    [
        ("w real [1,inf)", "0.5", "it should be a finite number in [1, inf)"),
        ("n int [2,8]", "9", "it should be an integer in [2, 8]"),
        ("c choice a,b", "z", "it should be one of a,b"),
    ],
    ids=["real", "int", "choice"],
)
def test_warn_turns_a_failed_rule_into_a_warning(lammps, check, value, should):
    name = check.split()[0]
    res = lammps(deck(f"check_variable warn {check} because 'too narrow'"), variables={name: value})
    assert res.returncode == 0 and AFTER in res.stdout, res.output[-1500:]
    warning = f"WARNING: Deck variable: {name} = {value} is doubtful (too narrow); {should}"
    assert warning in res.output, res.output[-1500:]
    assert not any(l.startswith("ERROR") for l in res.output.splitlines())


def test_from_names_the_variables_a_derived_value_comes_from(lammps):
    """A derived quantity is checked with the variables that caused it named, with their values,
    and (being no input) is not among the names -var may set."""
    line = "check_variable n real [2,10] from f,dt because 'steps per cycle'"
    res = lammps(
        deck(
            "variable f index 0.5",
            "variable dt index 1e-12",
            "variable n string $(1/v_f/v_dt)",
            line,
        )
    )
    error = refused(res)
    assert (
        "Deck variable: n = 2000000000000 (from f = 0.5, dt = 1e-12) is not allowed (steps per "
        "cycle); it must be a finite number in [2, 10]"
    ) in error, error
    checks = (
        "check_variable x int [0,9]",
        "variable n string 5",
        "check_variable n real [2,10] from x",
    )
    res = lammps(
        deck(*checks, "check_variable command_line"), name="known", variables={"x": "1", "zz": "2"}
    )
    known = refused(res).split("the deck's variables are: ")[1].split()
    assert "x" in known and "n" not in known, known


def test_from_names_a_defined_variable(lammps):
    error = refused(lammps(deck("check_variable x int [1,2] from nothing"), variables={"x": "1"}))
    assert "check_variable: 'from' names nothing, which is not defined" in error, error


def test_warn_is_silent_for_a_good_value(lammps):
    passes(lammps(deck("check_variable warn w real [1,inf)"), variables={"w": "3"}))


def test_warn_does_not_soften_path_rules(lammps, tmp_path):
    error = refused(lammps(deck("check_variable warn p path"), variables={"p": "a b"}))
    assert "p = 'a b' is not allowed; it must be a path without spaces" in error, error


CHECKED = "check_variable x int [1,10] y choice a,b"


def test_command_line_passes_checked_and_named_variables(lammps):
    line = "check_variable command_line driver"
    passes(lammps(deck(CHECKED, line), variables={"x": "3", "y": "a", "driver": "1"}))


def test_command_line_stops_on_a_variable_the_deck_does_not_know(lammps):
    line = "check_variable command_line driver"
    res = lammps(deck(CHECKED, line), variables={"x": "3", "y": "a", "xx": "4", "zz": "5"})
    error = refused(res)
    assert "-var xx, zz is not a variable of this deck (misspelt?)" in error, error
    known = error.split("the deck's variables are: ")[1].split()
    assert {"x", "y", "driver"} <= set(known) and "xx" not in known, error


def test_command_line_knows_only_variables_checked_before_it(lammps):
    """A variable checked after the command-line check is unknown to it."""
    res = lammps(
        deck("check_variable x int [1,10]", "check_variable command_line", "check_variable y path"),
        variables={"x": "3", "y": "a"},
    )
    assert "-var y is not a variable of this deck" in refused(res)


def test_command_line_warns_about_a_name_given_twice_and_keeps_the_first(lammps):
    res = lammps(
        deck(CHECKED, "check_variable command_line", 'print "x is ${x}"'),
        variables={"y": "a"},
        args=("-var", "x", "3", "-var", "x", "7"),
    )
    assert res.returncode == 0 and AFTER in res.stdout, res.output[-1500:]
    assert "-var x is given 2 times: LAMMPS keeps the first value (3)" in res.output
    assert "x is 3" in res.stdout


@pytest.mark.parametrize(
    "line, message",
    [
        ("check_variable", "Illegal check_variable command"),
        ("check_variable x int", "Illegal check_variable command"),
        ("check_variable x", "Illegal check_variable command"),
        (
            "check_variable nothing int [1,2]",
            "check_variable: deck variable nothing is not defined",
        ),
        ("check_variable x integer [1,2]", "kind integer for x must be int, real, choice, path"),
        (
            "check_variable x int [1;2]",
            "range [1;2] for x is not an interval like [1,10] or (0,inf)",
        ),
        ("check_variable x int 1,2", "range 1,2 for x is not an interval"),
        ("check_variable x real [2,1]", "range [2,1] for x is not an interval"),
        ("check_variable x real [0,abc)", "range [0,abc) for x is not an interval"),
    ],
    ids=[
        "no arguments",
        "no range",
        "no kind",
        "undefined",
        "unknown kind",
        "semicolon",
        "no brackets",
        "empty interval",
        "bound a word",
    ],
)
def test_malformed_check_stops_naming_what_is_wrong(lammps, line, message):
    error = refused(lammps(deck(line), variables={"x": "1"}))
    assert message in error, error


@pytest.mark.parametrize("engine", hosts.MODES)
def test_checks_pass_and_stop_on_every_host(lammps, engine):
    """The command as the plugin registers it in each host."""
    line = "check_variable x int [1,10] p path"
    passes(lammps(deck(line), name="good", variables={"x": "10", "p": "a/b"}, engine=engine))
    error = refused(
        lammps(deck(line), name="bad", variables={"x": "11", "p": "a/b"}, engine=engine)
    )
    assert "x = 11 is not allowed; it must be an integer in [1, 10]" in error, error


# ---------------------------------------------------------------------------------------------
# output: a file the deck writes next, checked writable


def test_output_passes_a_writable_file_and_leaves_it_as_it_was(lammps, tmp_path):
    """The check creates no file and truncates none."""
    new = tmp_path / "new.data"
    passes(lammps(deck("check_variable f output"), variables={"f": new}))
    assert not new.exists()
    old = tmp_path / "old.data"
    old.write_text("kept\n")
    passes(lammps(deck("check_variable f output"), name="old", variables={"f": old}))
    assert old.read_text() == "kept\n"


@pytest.mark.parametrize(
    "where, why",
    [("dir", "Is a directory"), ("none/f.data", "No such file or directory")],
    ids=["a directory", "in no directory"],
)
def test_output_stops_io_error_on_a_file_that_cannot_be_opened(lammps, tmp_path, where, why):
    (tmp_path / "dir").mkdir()
    f = tmp_path / where
    res = lammps(deck("check_variable f output"), variables={"f": f})
    error = refused(res)
    assert error.startswith(
        f"ERROR: [io_error] check_variable: f = {f}: cannot open for writing '{f}': {why}"
    ), error
    assert res.ending.kind == "io_error"


def test_output_is_checked_as_a_path_first(lammps, tmp_path):
    spaced = tmp_path / "a b.data"
    error = refused(lammps(deck("check_variable f output"), variables={"f": spaced}))
    assert f"f = '{spaced}' is not allowed; it must be a path without spaces" in error, error
    assert not spaced.exists()


def test_a_base_data_file_the_scene_cannot_write_stops_it_io_error(tmp_path):
    """in.sawtooth writes the base's data file with print, whose own ERROR on a file it cannot
    open has no tag: the deck stops [io_error] naming the file before print tries."""
    out = (tmp_path / "run").resolve()
    (out / "base.data").mkdir(parents=True)
    res = scene.run_scene(out, **scene.TINY)
    assert res.returncode != 0 and res.ending.kind == "io_error", res.output[-1500:]
    assert (
        f"[io_error] check_variable: base_data = {out}/base.data: cannot open for writing "
        f"'{out}/base.data': Is a directory" in res.ending.message
    ), res.ending.message
    assert "Cannot open print file" not in res.output


# lines N: a file the deck wrote, checked whole


def test_lines_passes_the_file_print_wrote(lammps, tmp_path):
    """What print writes, a line per print and a blank one after a triple-quoted text, is what
    the rule counts."""
    out = tmp_path / "f.data"
    prints = [f'print """head\n""" file {out} screen no']
    prints += [f'print "line {k}" append {out} screen no' for k in range(3)]
    passes(lammps(deck(*prints, "check_variable f lines 5"), variables={"f": out}))
    assert out.read_text() == "head\n\nline 0\nline 1\nline 2\n"
    empty = tmp_path / "empty.data"
    empty.write_text("")
    passes(lammps(deck("check_variable f lines 0"), name="empty", variables={"f": empty}))


@pytest.mark.parametrize(
    "text, held",
    [
        ("a\nb\n", "it holds 2 of the 3 lines"),
        ("a\nb\nc", "it holds 2 of the 3 lines"),
        ("a\nb", "it holds 1 of the 3 lines the deck printed into it, and part of the next"),
        ("", "it holds 0 of the 3 lines"),
    ],
    ids=["a line short", "the last newline lost", "cut in a line", "empty"],
)
def test_lines_stops_io_error_on_a_file_cut_short_and_removes_it(lammps, tmp_path, text, held):
    cut = tmp_path / "f.data"
    cut.write_text(text)
    res = lammps(deck("check_variable f lines 3"), variables={"f": cut})
    error = refused(res)
    assert error.startswith(
        f"ERROR: [io_error] check_variable: the file '{cut}' is incomplete: "
    ), error
    assert held in error and res.ending.message.endswith("; removed"), error
    assert res.ending.kind == "io_error"
    assert not cut.exists()


def test_lines_stops_io_error_on_a_missing_file(lammps, tmp_path):
    missing = tmp_path / "none.data"
    res = lammps(deck("check_variable f lines 3"), variables={"f": missing})
    error = refused(res)
    assert error.startswith(
        f"ERROR: [io_error] check_variable: cannot read '{missing}': No such file or directory"
    ), error
    assert res.ending.kind == "io_error"


@pytest.mark.parametrize("text", ["a\nb\nc\nd\n", "a\nb\nc\nd"], ids=["a line", "a part"])
def test_lines_stops_on_more_than_the_deck_wrote_and_keeps_the_file(lammps, tmp_path, text):
    """More lines than the deck printed is the deck's own count gone wrong, no failed write."""
    f = tmp_path / "f.data"
    f.write_text(text)
    res = lammps(deck("check_variable f lines 3"), variables={"f": f})
    error = refused(res)
    assert f"Deck variable: f = {f}: the file holds more than the 3 lines the deck wrote" in error
    assert res.ending.kind == "error" and f.read_text() == text


@pytest.mark.parametrize("count", ["2.0", "-1", "0x3", "many"])
def test_lines_needs_a_decimal_count(lammps, tmp_path, count):
    f = tmp_path / "f.data"
    f.write_text("a\n")
    error = refused(lammps(deck(f"check_variable f lines {count}"), variables={"f": f}))
    assert f"check_variable: line count {count} for f is not a decimal integer >= 0" in error
    assert f.exists()


def test_lines_is_checked_as_a_path_first(lammps, tmp_path):
    spaced = tmp_path / "a b.data"
    spaced.write_text("a\n")
    error = refused(lammps(deck("check_variable f lines 1"), variables={"f": spaced}))
    assert f"f = '{spaced}' is not allowed; it must be a path without spaces" in error, error


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("engine", hosts.MODES)
def test_lines_on_every_host(lammps, tmp_path, engine, ranks):
    """Rank 0 reads the file (print writes it there); every rank stops alike."""
    whole = tmp_path / "whole.data"
    whole.write_text("a\nb\n")
    good = lammps(
        deck("check_variable f lines 2"), "good", variables={"f": whole}, engine=engine, ranks=ranks
    )
    passes(good)
    cut = tmp_path / "cut.data"
    cut.write_text("a\nb")
    res = lammps(
        deck("check_variable f lines 2"), "bad", variables={"f": cut}, engine=engine, ranks=ranks
    )
    error = refused(res)
    assert error.startswith(f"ERROR: [io_error] check_variable: the file '{cut}' is incomplete")
    assert engines.classify(res.returncode, res.output).kind == "io_error"
    assert not cut.exists()
