"""The VOC file of a plain annotation written from a template: the bytes lxml's builder gives
(``voc.to_voc_bytes``'s slow path, the reference), at a tenth of its cost on a save.

Plain means no kept foreign XML (it must be re-parsed and re-indented) and no control or
non-character in any text (lxml escapes or refuses those): for anything else ``template_bytes``
returns None and the builder writes the file. ``tests/unit/test_voc_template_matches_lxml.py``
compares the two on randomised annotations.
"""

from __future__ import annotations

import re

from ..model import ImageAnnotation

# What lxml escapes in text (& < >) or attributes (also "), and what the template leaves to it.
_SPECIAL = re.compile('[&<>"\x00-\x1f\x7f-\x9f\ud800-\udfff\ufffe\uffff]')
_ODD = re.compile('[\x00-\x1f\x7f-\x9f\ud800-\udfff\ufffe\uffff]')


class _NotPlain(Exception):
    """A text the builder must write."""


def _esc(text: str, attribute: bool = False) -> str:
    if _SPECIAL.search(text) is None:
        return text
    if _ODD.search(text) is not None:
        raise _NotPlain
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return text.replace('"', "&quot;") if attribute else text


def template_bytes(ann: ImageAnnotation) -> bytes | None:
    """The file's bytes, as the lxml builder writes them, or None when it must write them."""
    if ann.extra_xml or any(box.extra_xml for box in ann.boxes.values()):
        return None
    try:
        return "".join(_parts(ann)).encode("utf-8")
    except _NotPlain:
        return None


def _parts(ann: ImageAnnotation) -> list[str]:
    out = ['<annotation verified="yes">\n' if ann.verified else "<annotation>\n",
           f"\t<folder>{_esc(ann.folder)}</folder>\n",
           f"\t<filename>{_esc(ann.filename)}</filename>\n",
           f"\t<path>{_esc(ann.path)}</path>\n",
           "\t<source>\n\t\t<database>Unknown</database>\n\t</source>\n",
           f"\t<size>\n\t\t<width>{_esc(str(ann.width))}</width>\n"
           f"\t\t<height>{_esc(str(ann.height))}</height>\n"
           f"\t\t<depth>{_esc(str(ann.depth))}</depth>\n\t</size>\n",
           f"\t<segmented>{_esc(str(ann.segmented))}</segmented>\n"]
    rp = ann.robot_position
    if rp is not None:
        attrs = ""
        if rp.frame:
            attrs += f' frame="{_esc(rp.frame, True)}"'
        if rp.stamp_ns is not None:
            attrs += f' stamp_ns="{rp.stamp_ns}"'
        if rp.dt_ms is not None:
            attrs += f' dt_ms="{rp.dt_ms:.3f}"'
        out.append(f"\t<robot_position{attrs}>\n\t\t<x>{float(rp.x)!r}</x>\n"
                   f"\t\t<y>{float(rp.y)!r}</y>\n\t\t<z>{float(rp.z)!r}</z>\n"
                   "\t</robot_position>\n")
    for box in ann.boxes.values():
        out.append(f"\t<object>\n\t\t<id>{box.id}</id>\n\t\t<name>{_esc(box.label)}</name>\n"
                   f"\t\t<pose>{_esc(box.pose)}</pose>\n"
                   f"\t\t<truncated>{int(box.truncated)}</truncated>\n"
                   f"\t\t<difficult>{int(box.difficult)}</difficult>\n"
                   f"\t\t<bndbox>\n\t\t\t<xmin>{int(box.xmin)}</xmin>\n"
                   f"\t\t\t<ymin>{int(box.ymin)}</ymin>\n\t\t\t<xmax>{int(box.xmax)}</xmax>\n"
                   f"\t\t\t<ymax>{int(box.ymax)}</ymax>\n\t\t</bndbox>\n\t</object>\n")
    for rel in ann.relations.values():
        flag = f"\t\t<flag>{_esc(rel.flag)}</flag>\n" if rel.flag else ""
        out.append(f"\t<relation>\n\t\t<id>{rel.id}</id>\n"
                   f"\t\t<subject_id>{rel.subject_id}</subject_id>\n"
                   f"\t\t<predicate>{_esc(rel.predicate)}</predicate>\n"
                   f"\t\t<object_id>{rel.object_id}</object_id>\n{flag}\t</relation>\n")
    for un in ann.unresolved:
        out.append(f"\t<unresolved_relation>\n"
                   f"\t\t<subject_label>{_esc(un.subject_label)}</subject_label>\n"
                   f"\t\t<predicate>{_esc(un.predicate)}</predicate>\n"
                   f"\t\t<object_label>{_esc(un.object_label)}</object_label>\n"
                   f"\t\t<reason>{_esc(un.reason)}</reason>\n\t</unresolved_relation>\n")
    out.append("</annotation>\n")
    return out
