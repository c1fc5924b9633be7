"""The text layer of assimp's COLLADA parser: XML elements, integers and fast_atof floats.

assimp reads COLLADA through pugixml (namespaces ignored, elements visited in
document pre-order) and parses every number itself: floats with
``fast_atof`` (``fast_atof.h``), which is *not* correctly rounded (integer
part rounded once from uint64, at most 15 fraction digits scaled in double and
added in float, exponents through ``powf``), integers with assimp's clamping
and attributes with pugixml's ``as_int``. Python's ``float()`` differs in the
last bit often enough to move the tool's robot centre, so all of it is
reproduced here, together with :class:`ColladaFormatError`, which every
COLLADA module raises for what assimp refuses. Written from reading assimp
5.2.5 (``ColladaParser.cpp``, ``XmlParser.h``, ``fast_atof.h``), not copied.
"""

from __future__ import annotations

import re

import numpy as np
from lxml import etree

from irrt.io.assimp_math import powf

F32 = np.float32


class ColladaFormatError(ValueError):
    """The file is not a COLLADA document assimp would import (message says why)."""


# ------------------------------------------------------------ XML
def xml_root(data: bytes) -> etree._Element:
    """Parse without network access, entity expansion or comments."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=True,
                             remove_comments=True, remove_pis=True)  # fmt: skip
    try:
        return etree.fromstring(data, parser)
    except etree.XMLSyntaxError as e:
        raise ColladaFormatError(f"malformed XML: {e}") from None


def local_name(el: etree._Element) -> str:
    """The element name without namespace (assimp's pugixml ignores the default namespace)."""
    return el.tag.rpartition("}")[2] if isinstance(el.tag, str) else ""


def child_elements(el: etree._Element) -> list[etree._Element]:
    """Child elements (not comments or entities)."""
    return [c for c in el if isinstance(c.tag, str)]


def descendant_elements(el: etree._Element) -> list[etree._Element]:
    """Descendant elements in document order (assimp's pre-order XmlNodeIterator)."""
    return [c for c in el.iterdescendants() if isinstance(c.tag, str)]


# ------------------------------------------------------------ numbers
_FRAC_SCALE = np.array([0.0] + [float(f"1e-{k}") for k in range(1, 16)])  # assimp's fast_atof_table
_SEP = re.compile(r"[ \t\r\n]+")
_SKIP = re.compile(r"[ \t\r\n]*")
_SIMPLE = re.compile(r"[+-]?\d{1,18}(?:\.\d*)?(?:[eE][+-]?\d{1,9})?")
_NUMBER = re.compile(
    r"([+-]?)(?:([nN][aA][nN])|([iI][nN][fF])(?:[iI][nN][iI][tT][yY])?"
    r"|(\d*)(?:[.,](\d+)|(\.))?(?:[eE]([+-]?)(\d+))?)"
)


def _skip_blanks(s: str, pos: int) -> int:
    """The position after the blanks at ``pos`` (``_SKIP`` matches the empty string too)."""
    m = _SKIP.match(s, pos)
    assert m is not None
    return m.end()


def atof_at(s: str, pos: int) -> tuple[np.float32, int]:
    """One number at ``pos`` exactly as ``fast_atoreal_move<float>``; (value, end)."""
    m = _NUMBER.match(s, pos)
    assert m is not None  # every part is optional: the pattern matches the empty string
    sign, nan, inf, ip, frac, _dot, esign, edigits = m.groups()
    if nan:
        return F32(np.nan), m.end()
    if inf:
        return (F32(-np.inf) if sign == "-" else F32(np.inf)), m.end()
    if not ip and frac is None:
        raise ColladaFormatError(f"cannot parse {s[pos:pos + 20]!r} as a number")
    if len(ip) > 19 or (ip and int(ip) >= 2**64) or (edigits and len(edigits) > 19):
        raise ColladaFormatError(f"number too long: {s[pos:pos + 30]!r}")
    f = F32(np.uint64(int(ip))) if ip else F32(0)  # uint64 -> float, rounded once
    if frac is not None:  # up to 15 digits, scaled in double, added in float
        f = F32(f + F32(float(int(frac[:15])) * _FRAC_SCALE[min(len(frac), 15)]))
    if edigits:
        e = F32(np.uint64(int(edigits)))
        f = F32(f * powf(F32(10), -e if esign == "-" else e))
    return (-f if sign == "-" else f), m.end()


def _floats_vectorised(tokens: list[str]) -> np.ndarray:
    """The common case of :func:`parse_floats`: plain decimal tokens, same arithmetic."""
    a = np.array(tokens)
    neg = np.char.startswith(a, "-")
    mant, _, ex = np.char.partition(np.char.lower(np.char.lstrip(a, "+-")), "e").T
    ip, _, fp = np.char.partition(mant, ".").T
    f = ip.astype(np.uint64).astype(F32)
    fp = fp.astype("<U15")
    nd = np.char.str_len(fp)
    frac = np.where(nd > 0, fp, "0").astype(np.int64).astype(np.float64) * _FRAC_SCALE[nd]
    f = f + frac.astype(F32)
    has_e = np.char.str_len(ex) > 0
    if has_e.any():
        e = np.char.lstrip(ex[has_e], "+")
        mag = np.char.lstrip(e, "-").astype(np.int64).astype(F32)
        exps = np.where(np.char.startswith(e, "-"), -mag, mag)
        f[has_e] = f[has_e] * np.array([powf(F32(10), x) for x in exps], dtype=F32)
    return np.where(neg, -f, f).astype(F32)


def parse_floats(text: str, count: int) -> np.ndarray:
    """``count`` float32 values from a whitespace-separated list, as assimp reads them.

    Extra values are ignored and too few raise, as in assimp's ``float_array``.
    """
    s = text.strip(" \t\n\v\f\r")
    if count > len(s):  # every value takes a character: fail before allocating for a bogus count
        raise ColladaFormatError(f"expected {count} values in {len(s)} characters")
    tokens = _SEP.split(s, maxsplit=count) if s else []
    if len(tokens) >= count and all(_SIMPLE.fullmatch(t) for t in tokens[:count]):
        return _floats_vectorised(tokens[:count]) if count else np.zeros(0, F32)
    out, pos = np.empty(count, F32), 0
    for i in range(count):
        if pos >= len(s):
            raise ColladaFormatError(f"expected {count} values, found {i}")
        out[i], pos = atof_at(s, pos)
        pos = _skip_blanks(s, pos)
    return out


def parse_ints(text: str | None, what: str) -> np.ndarray:
    """Whitespace-separated integers (assimp clamps negative indices to 0)."""
    s = (text or "").strip(" \t\n\v\f\r")
    try:
        return np.maximum(np.array(_SEP.split(s) if s else [], dtype=np.int64), 0)
    except (ValueError, OverflowError):
        raise ColladaFormatError(f"bad integer in <{what}>") from None


def attr_int(el: etree._Element, name: str, default: int = 0) -> int:
    """An integer attribute as pugixml's as_int reads it (leading digits, clamped to 32 bits; else ``default``)."""
    m = re.match(r"\s*([+-]?\d+)", el.get(name, ""))
    return min(max(int(m.group(1)), -(2**31)), 2**31 - 1) if m else default
