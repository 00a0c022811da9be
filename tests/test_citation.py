"""The project files a cited tool needs: CITATION.cff checked against the Citation File Format
1.2.0 definitions (the keys each object may have, the type and format of each value: dates
YYYY-MM-DD, URLs, DOIs, strings against lists) and LICENSE, both matching pyproject.toml."""

import copy
import datetime
import re
import tomllib

import pytest
import yaml

from .conftest import REPO

CFF = yaml.safe_load((REPO / "CITATION.cff").read_text())
PROJECT = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]

# --- value types of the CFF 1.2.0 definitions ----------------------------------------------------
DOI = re.compile(r"^10\.\d{4,9}(\.\d+)?/[A-Za-z0-9:/_;\-\.\(\)\[\]\\]+$")
URL = re.compile(r"^(https|http|ftp|sftp)://.+")
ORCID = re.compile(r"^https://orcid\.org/[0-9]{4}-[0-9]{4}-[0-9]{4}-[0-9]{3}[0-9X]{1}$")
EMAIL = re.compile(r"^[\S]+@[\S]+\.[\S]{2,}$")
DATE = re.compile(r"^[0-9]{4}-[0-9]{2}-[0-9]{2}$")
SWH = re.compile(r"^swh:1:(snp|rel|rev|dir|cnt):[0-9a-fA-F]{40}$")


def _string(v):
    return None if isinstance(v, str) and v.strip() else "a non-empty string"


def _pattern(rx, what):
    return lambda v: None if isinstance(v, str) and rx.match(v) else what


def _date(v):
    # YAML reads an unquoted 2026-12-13 as a date; a quoted one stays text and must still be one.
    if isinstance(v, datetime.date):
        return None
    if isinstance(v, str) and DATE.match(v):
        try:
            datetime.date.fromisoformat(v)
            return None
        except ValueError:
            pass
    return "a date YYYY-MM-DD"


def _integer(v):
    return None if isinstance(v, int) and not isinstance(v, bool) else "an integer"


def _string_or_number(v):
    return None if (isinstance(v, (str, int, float)) and not isinstance(v, bool) and str(v).strip()) \
        else "a string or a number"


def _list_of(check, what):
    def f(v):
        if not isinstance(v, list) or not v:
            return f"a non-empty list of {what}"
        return next((f"a list of {what}: item {i} is not ({e})" for i, x in enumerate(v) if (e := check(x))), None)
    return f


def _one_of(values):
    return lambda v: None if v in values else f"one of {sorted(values)}"


def _object(keys, required=()):
    """An object of the definitions: only ``keys`` (each with its check), ``required`` present."""
    def f(v):
        if not isinstance(v, dict):
            return "an object"
        errors = [f"lacks {k}" for k in required if k not in v]
        errors += [f"has the key {k!r}, not one of the definition's" for k in v if k not in keys]
        errors += [f"{k}: not {e}" for k, val in v.items() if k in keys and (e := keys[k](val))]
        return "; ".join(errors) or None
    return f


URL_CHECK = _pattern(URL, "a URL")
DOI_CHECK = _pattern(DOI, "a DOI (10.NNNN/..., without a resolver)")
CONTACT_KEYS = {"address": _string, "alias": _string, "city": _string, "country": _pattern(re.compile("^[A-Z]{2}$"), "an ISO 3166 code"),
                "email": _pattern(EMAIL, "an e-mail address"), "fax": _string, "orcid": _pattern(ORCID, "an ORCID URL"),
                "post-code": _string_or_number, "region": _string, "tel": _string, "website": URL_CHECK}
PERSON = _object({**CONTACT_KEYS, "family-names": _string, "given-names": _string, "name-particle": _string,
                  "name-suffix": _string, "affiliation": _string})
ENTITY = _object({**CONTACT_KEYS, "name": _string, "date-end": _date, "date-start": _date, "location": _string},
                 required=("name",))


def _person_or_entity(v):
    # A person has no "name"; an entity has one (and no family-names).
    return ENTITY(v) if isinstance(v, dict) and "name" in v else PERSON(v)


AUTHORS = _list_of(_person_or_entity, "persons or entities")
IDENTIFIERS = _list_of(_object({"type": _one_of({"doi", "url", "swh", "other"}), "value": _string,
                                "description": _string}, required=("type", "value")), "identifiers")
LICENSE = lambda v: _string(v) if not isinstance(v, list) else _list_of(_string, "SPDX identifiers")(v)  # noqa: E731
# Keys that a reference and the root share, with the same types.
COMMON = {"abstract": _string, "authors": AUTHORS, "commit": _string, "contact": AUTHORS,
          "date-released": _date, "doi": DOI_CHECK, "identifiers": IDENTIFIERS,
          "keywords": _list_of(_string, "strings"), "license": LICENSE, "license-url": URL_CHECK,
          "repository": URL_CHECK, "repository-artifact": URL_CHECK, "repository-code": URL_CHECK,
          "title": _string, "url": URL_CHECK, "version": _string_or_number}
REFERENCE_TYPES = {"art", "article", "audiovisual", "bill", "blog", "book", "catalogue", "conference",
                   "conference-paper", "data", "database", "dictionary", "edited-work", "encyclopedia",
                   "film-broadcast", "generic", "government-document", "grant", "hearing",
                   "historical-work", "legal-case", "legal-rule", "magazine-article", "manual", "map",
                   "multimedia", "music", "newspaper-article", "pamphlet", "patent", "personal-communication",
                   "proceedings", "report", "serial", "slides", "software", "software-code",
                   "software-container", "software-executable", "software-virtual-machine",
                   "sound-recording", "standard", "statute", "thesis", "unpublished", "video", "website"}
REFERENCE = _object({
    **COMMON, "type": _one_of(REFERENCE_TYPES), "collection-doi": DOI_CHECK, "collection-title": _string,
    "collection-type": _string, "conference": ENTITY, "copyright": _string, "database": _string,
    "database-provider": ENTITY, "date-accessed": _date, "date-downloaded": _date, "date-published": _date,
    "department": _string, "edition": _string, "editors": AUTHORS, "editors-series": AUTHORS, "end": _string_or_number,
    "entry": _string, "filename": _string, "format": _string, "institution": ENTITY, "isbn": _string,
    "issn": _string, "issue": _string_or_number, "issue-date": _string, "issue-title": _string,
    "journal": _string, "languages": _list_of(_string, "ISO 639 codes"), "loc-end": _string_or_number,
    "loc-start": _string_or_number, "location": ENTITY, "medium": _string,
    "month": lambda v: None if v in range(1, 13) or v in [str(m) for m in range(1, 13)] else "a month 1-12",
    "nihmsid": _string, "notes": _string, "number": _string_or_number, "number-volumes": _string_or_number,
    "pages": _string_or_number, "patent-states": _list_of(_string, "strings"), "pmcid": _string,
    "publisher": ENTITY, "recipients": AUTHORS, "scope": _string, "section": _string_or_number,
    "senders": AUTHORS, "start": _string_or_number, "status": _one_of({"abstract", "advance-online", "in-preparation",
                                                                       "in-press", "preprint", "submitted"}),
    "term": _string, "thesis-type": _string, "translators": AUTHORS, "volume": _string_or_number,
    "volume-title": _string, "year": _integer, "year-original": _integer}, required=("type", "title", "authors"))
ROOT = _object({**COMMON, "cff-version": _string, "message": _string, "type": _one_of({"software", "dataset"}),
                "preferred-citation": REFERENCE, "references": _list_of(REFERENCE, "references")},
               required=("cff-version", "message", "title", "authors"))


def test_citation_follows_the_cff_definitions_and_matches_pyproject():
    assert ROOT(CFF) is None, ROOT(CFF)
    assert CFF["cff-version"] == "1.2.0" and CFF["type"] == "software"
    assert CFF["version"] == PROJECT["version"]
    assert CFF["license"] == PROJECT["license"] == "GPL-2.0-only"  # an SPDX expression in both


@pytest.mark.parametrize("edit, message", [
    (lambda c: c.update({"date-released": "13-12-2026"}), "date-released: not a date"),
    (lambda c: c.update({"date-released": "2026-13-01"}), "date-released: not a date"),
    (lambda c: c.update({"repository-code": "not a url"}), "repository-code: not a URL"),
    (lambda c: c["references"][0].update({"issue": [2235]}), "issue: not a string or a number"),
    (lambda c: c["references"][0].update({"notes": ["a", "b"]}), "notes: not a non-empty string"),
    (lambda c: c["authors"][0].update({"role": "x"}), "has the key 'role'"),
    (lambda c: c["references"][0]["authors"][0].update({"role": "x"}), "has the key 'role'"),
    (lambda c: c["references"][0].update({"doi": "https://doi.org/10.1098/rsta.2021.0260"}), "doi: not a DOI"),
    (lambda c: c["references"][0].update({"year": "2022"}), "year: not an integer"),
    (lambda c: c["references"][0].update({"type": "paper"}), "type: not one of"),
    (lambda c: c.update({"keywords": "sea ice"}), "keywords: not a non-empty list"),
    (lambda c: c.pop("message"), "lacks message"),
])
def test_each_kind_of_bad_value_is_refused(edit, message):
    bad = copy.deepcopy(CFF)
    edit(bad)
    assert message in (ROOT(bad) or ""), ROOT(bad)


@pytest.mark.parametrize("ref", CFF["references"], ids=lambda r: r["title"][:40])
def test_every_reference_is_plausible(ref):
    assert 1900 < ref["year"] <= datetime.date.today().year
    if ref["type"] == "article":
        assert ref.get("journal"), ref["title"]


def test_the_seed_study_and_the_engines_are_cited():

    dois = {r.get("doi") for r in CFF["references"]}
    assert {"10.1098/rsta.2021.0260",  # Herman 2022, the seed study
            "10.1016/j.cpc.2021.108171",  # LAMMPS (Thompson et al. 2022)
            "10.1504/PCFD.2012.047457",  # LIGGGHTS (Kloss et al. 2012)
            "10.1038/nature04801",  # mu(I) (Jop et al. 2006)
            "10.1088/0022-3719/5/15/006",  # Lees-Edwards boundaries
            "10.1016/S0010-4655(03)00467-3"} <= dois  # autocorrelation error estimate (Wolff 2004)


def test_license_is_the_gpl_2_that_pyproject_names():
    text = (REPO / "LICENSE").read_text()
    assert text.split("\n")[0].strip() == "GNU GENERAL PUBLIC LICENSE"
    assert text.split("\n")[1].strip() == "Version 2, June 1991"
    assert "TERMS AND CONDITIONS FOR COPYING, DISTRIBUTION AND MODIFICATION" in text
