"""`bench batch --junit`: written with ElementTree, valid against the JUnit schema (the subset
of Jenkins' junit-10.xsd in tests/bench/data/, checked structurally with ElementTree since
neither xmlschema nor lxml is installed) for any scenario name, file name or message."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from bench.batch import BatchRow, junit_xml, xml_text

XSD = Path(__file__).parent / "data" / "junit-10-subset.xsd"
XS = "{http://www.w3.org/2001/XMLSchema}"


@dataclass(frozen=True)
class Decl:
    """What the schema says of one element."""

    children: frozenset[str]
    required: frozenset[str]
    attributes: frozenset[str]
    text: bool  # mixed content or a simple string type


def schema(path: Path = XSD) -> dict[str, Decl]:
    """The global element declarations of an XSD made of refs, choices and sequences."""
    decls = {}
    for el in ET.parse(path).getroot().findall(f"{XS}element"):
        ctype = el.find(f"{XS}complexType")
        if ctype is None:
            assert el.get("type") == "xs:string", el.get("name")
            decls[el.get("name")] = Decl(frozenset(), frozenset(), frozenset(), True)
            continue
        attrs = ctype.findall(f"{XS}attribute")
        decls[el.get("name")] = Decl(
            frozenset(e.get("ref") for e in ctype.iter(f"{XS}element")),
            frozenset(a.get("name") for a in attrs if a.get("use") == "required"),
            frozenset(a.get("name") for a in attrs), ctype.get("mixed") == "true")
    return decls


def validate(root: ET.Element, decls: dict[str, Decl], top: str = "testsuites") -> None:
    """AssertionError naming the first place where `root` breaks the schema."""
    assert root.tag == top, root.tag
    stack = [root]
    while stack:
        el = stack.pop()
        d = decls.get(el.tag)
        assert d is not None, f"undeclared element {el.tag}"
        assert d.required <= set(el.attrib), (el.tag, d.required - set(el.attrib))
        assert set(el.attrib) <= d.attributes, (el.tag, set(el.attrib) - d.attributes)
        if not d.text:
            assert not (el.text or "").strip(), f"text in {el.tag}"
        for child in el:
            assert child.tag in d.children, f"{child.tag} inside {el.tag}"
            if not d.text:
                assert not (child.tail or "").strip(), f"text in {el.tag}"
            stack.append(child)


DECLS = schema()


def _check(value, unit="%", passed=False):
    return {"name": "mission_fuel_error", "passed": passed, "value": value, "unit": unit,
            "limit": 1.5}


def test_the_schema_subset_reads_as_expected():
    assert DECLS["testsuite"].required == {"name", "tests", "failures", "errors"}
    assert DECLS["testcase"].required == {"name"}
    assert DECLS["testcase"].children == {"skipped", "error", "failure", "system-out",
                                          "system-err"}
    assert DECLS["testsuites"].children == {"testsuite"}


def test_validator_rejects_what_the_schema_forbids():
    for bad in ('<testsuites><testcase name="x"/></testsuites>',
                '<testsuites><testsuite name="a" tests="1" failures="0"/></testsuites>',
                '<testsuites><testsuite name="a" tests="0" failures="0" errors="0" '
                'colour="red"/></testsuites>'):
        try:
            validate(ET.fromstring(bad), DECLS)
        except AssertionError:
            continue
        raise AssertionError(f"accepted {bad}")


def test_batch_junit_is_valid_with_failures_errors_and_totals():
    rows = [BatchRow("s/a.toml", 1, result={"scenario": "a", "checks": [
                _check(2.0), {**_check(0.1, passed=True), "name": "time_windows"}]}),
            BatchRow("s/b.toml", 3, error="worker died (its process ended abruptly)"),
            BatchRow("s/c.toml", 3, error="interrupted: not started")]
    root = ET.fromstring(junit_xml(rows))
    validate(root, DECLS)
    assert (root.get("tests"), root.get("failures"), root.get("errors")) == ("4", "1", "2")
    a, b, c = root
    assert [x.get("name") for x in a] == ["mission_fuel_error", "time_windows"]
    assert a.find("testcase/failure").get("message") == (
        "mission_fuel_error: 2.0 % against limit 1.5")
    assert b.get("name") == "b" and b.get("file") == "s/b.toml"
    assert b.find("testcase[@name='run']/error").get("message").startswith("worker died")
    assert c.find("testcase/error").get("message") == "interrupted: not started"


NASTY = st.lists(st.one_of(
    st.characters(codec=None),  # any code point, lone surrogates and controls included
    st.sampled_from(["]]>", "<", "&", '"', "'", "\x00", "\x1b", "\r", "\n", "\t", "\ufffe",
                     "<![CDATA[", "&amp;", "\ud800", "\r\n"])), max_size=20).map("".join)


@settings(max_examples=300, deadline=None)
@given(name=NASTY, path=NASTY, message=NASTY, check=NASTY, unit=NASTY)
def test_any_text_gives_valid_junit_that_reads_back(name, path, message, check, unit):
    rows = [BatchRow(path, 1, result={"scenario": name, "checks": [
                {**_check(3.0, unit=unit), "name": check}]}),
            BatchRow(path, 2, error=message)]
    text = junit_xml(rows)
    text.encode("utf-8")  # no lone surrogate left: the declared encoding can carry it
    root = ET.fromstring(text)
    validate(root, DECLS)
    flown, failed = root
    assert flown.get("name") == xml_text(name or Path(path).stem)
    assert flown.get("file") == failed.get("file") == xml_text(path)
    (case,) = flown
    assert case.get("name") == xml_text(check)
    assert case.find("failure").get("message") == xml_text(
        f"{check}: 3.0 {unit} against limit 1.5")
    assert failed.find("testcase/error").get("message") == xml_text(message or "exit 2")


def test_xml_text_keeps_allowed_characters_and_escapes_the_others():
    assert xml_text('a]]>&<"\t\r\n€😀') == 'a]]>&<"\t\r\n€😀'
    assert xml_text("a\x00b\x1b\ud800\ufffe") == "a\\x00b\\x1b\\ud800\\ufffe"
