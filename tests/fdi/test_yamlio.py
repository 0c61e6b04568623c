"""The one YAML loader: bounded, no duplicate keys, exit 2 through the CLI (issue 17, findings
2, 7, 9 and 10)."""

from __future__ import annotations

import pytest

from fdi.errors import ModelError, TestbedError
from fdi.yamlio import YamlLimits, load_yaml, parse_yaml
from testbed.cli import main


class DocError(TestbedError, ValueError):
    """The caller's error class (the loader raises whatever class it is given)."""


def _bomb(levels: int, width: int = 9) -> str:
    lines = ["a0: &a0 [" + ", ".join(["x"] * width) + "]"]
    for i in range(1, levels + 1):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * width) + "]")
    return "\n".join(lines) + "\n"


def _fails(text: str, match: str, **kw) -> str:
    with pytest.raises(DocError, match=match) as info:
        parse_yaml(text, "in.yaml", error=DocError, **kw)
    message = str(info.value)
    assert "\n" not in message and message.startswith("in.yaml")
    return message


def test_alias_bomb_is_refused_before_it_expands() -> None:
    """A few hundred bytes of nested aliases stand for 9**7 = 4.8 million nodes."""
    text = _bomb(7)
    assert len(text) < 600
    _fails(text, "more than 500,000 nodes")


def test_alias_budget_and_recursive_aliases() -> None:
    ok = parse_yaml("base: &b {k: 1, d: 2}\nx: *b\ny: [*b, *b]\n", "in.yaml", error=DocError)
    assert ok.data["y"] == [{"k": 1, "d": 2}] * 2
    many = "a: &a 1\nb: [" + ", ".join(["*a"] * 101) + "]\n"
    _fails(many, "more than 100 aliases")
    _fails("a: &x [1, *x]\n", "refers to a node that contains it")


def test_duplicate_keys_name_both_lines() -> None:
    message = _fails("seed: 7\nname: run\nseed: 8\n", "duplicate key")
    assert message == "in.yaml:3:1: seed: duplicate key 'seed' (first at line 1)"
    _fails(
        "flight:\n  wind: {north: 1,\n    north: 2}\n",
        r"flight\.wind\.north: duplicate key 'north' \(first at line 2\)",
    )
    _fails("1: a\n0x1: b\n", "duplicate key")  # the same integer spelled twice
    assert parse_yaml("a: 1\nb: {a: 2}\n", "in.yaml", error=DocError).data == {"a": 1, "b": {"a": 2}}


def test_depth_is_bounded() -> None:
    _fails("x:\n  " + "- " * 5000 + "1\n", "nested deeper than 64 levels")
    _fails("a: " + "[" * 5000 + "]" * 5000, "nested|nesting")
    ok = "a: " + "[" * 63 + "]" * 63
    assert parse_yaml(ok, "in.yaml", error=DocError).data["a"] is not None


def test_size_and_node_count_are_bounded(tmp_path) -> None:
    _fails("a: " + "x" * (9 * 1024 * 1024), "8,388,608-byte limit")
    _fails("[" + "1, " * 600_000 + "1]", "more than 500,000 nodes")
    _fails("[1, 2, 3, 4]", "more than 3 nodes", limits=YamlLimits(max_nodes=3))
    big = tmp_path / "big.yaml"
    big.write_bytes(b"a: " + b"x" * (9 * 1024 * 1024))
    with pytest.raises(ModelError, match="byte limit"):
        load_yaml(big, error=ModelError)


def test_malformed_values_are_the_callers_error() -> None:
    _fails("when: 2020-13-45\n", "month must be in 1..12")
    _fails("n: " + "9" * 5000 + "\n", "malformed YAML value")
    _fails("a: !!python/object/apply:os.system ['true']\n", "could not determine a constructor")
    _fails("a: b\n---\nc: d\n", "expected a single document")
    _fails("a: [1, 2\n", "malformed YAML")


def test_unreadable_files(tmp_path) -> None:
    with pytest.raises(ModelError, match="file not found"):
        load_yaml(tmp_path / "nope.yaml", error=ModelError)
    with pytest.raises(ModelError, match="cannot read"):
        load_yaml(tmp_path, error=ModelError)
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(ModelError, match="not UTF-8"):
        load_yaml(bad, error=ModelError)


def test_yaml_1_2_exponent_floats() -> None:
    doc = parse_yaml(
        "a: 1e-3\nb: 6.4e6\nc: 1.0e5\nd: -.5E+2\ne: '1e3'\nf: e5\ng: 1e\nh: 1.5\n",
        "in.yaml",
        error=DocError,
    )
    assert doc.data == {
        "a": 0.001,
        "b": 6.4e6,
        "c": 1e5,
        "d": -50.0,
        "e": "1e3",
        "f": "e5",
        "g": "1e",
        "h": 1.5,
    }


def test_lines_and_messages_unchanged() -> None:
    doc = parse_yaml("a:\n  b: [1, 2]\n  c: {d: 3}\n", "in.yaml", error=DocError)
    assert doc.lines[("a",)] == 1 and doc.line(("a", "b", 1)) == 2 and doc.line(("a", "c", "d", "e")) == 3
    assert doc.where(("a", "c", "d")) == "in.yaml:3: a.c.d"
    assert str(doc.fail(DocError, ("a", "b"), "bad")) == "in.yaml:2: a.b: bad"


@pytest.mark.parametrize(
    "text",
    [
        _bomb(7),
        "name: m\nname: n\nvariables: {unknown: [x], measured: [y]}\nequations: [{id: e, eq: 'y = x'}]\n",
        "name: m\nvariables:\n  " + "- " * 5000 + "x\n",
    ],
    ids=["alias-bomb", "duplicate-key", "deep"],
)
def test_cli_answers_bad_yaml_with_one_line_and_exit_2(tmp_path, capsys, text: str) -> None:
    path = tmp_path / "model.yaml"
    path.write_text(text, encoding="utf-8")
    assert main(["analyze", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("testbed analyze: error: ") and err.count("\n") == 1 and "Traceback" not in err
