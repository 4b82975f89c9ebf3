"""The names of the annotation file formats. The reference tool's JSON is called ``reference``
everywhere; ``createml-rel`` and ``createml_rel``, its older spellings on the command line and
in saved settings, are still accepted and mean the same."""

from __future__ import annotations

VOC, REFERENCE = "voc", "reference"
ALIASES = {"createml-rel": REFERENCE, "createml_rel": REFERENCE}


def canonical_format(name: str) -> str:
    """``name`` with an old spelling of a format replaced by the format's name."""
    return ALIASES.get(name, name)
