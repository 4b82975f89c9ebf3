"""``stats --plot OUT.png``: the class, predicate and triple counts as bar charts, drawn with
Pillow (already a dependency), so no plotting library is needed."""

from __future__ import annotations

import io

from PIL import Image, ImageDraw, ImageFont

from .atomic import atomic_write_bytes
from .stats import DatasetStats

WIDTH, BAR_H, GAP, LABEL_W, MARGIN = 900, 18, 6, 330, 16
COLOURS = ((70, 130, 180), (60, 160, 90), (200, 120, 40))
MAX_BARS = 15


def _font(size: int) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    try:
        return ImageFont.load_default(size=size)
    except (TypeError, OSError):  # Pillow without FreeType: the fixed bitmap font
        return ImageFont.load_default()


def _clip(text: str, limit: int = 48) -> str:
    """Labels are the user's (one was over a million characters): Pillow refuses text over 1M
    characters, and nobody reads more than a line."""
    return text if len(text) <= limit else text[:limit - 3] + "..."


def chart_sections(st: DatasetStats) -> list[tuple[str, list[tuple[str, int]]]]:
    triples = [(f"{s} · {p} · {o}", n) for (s, p, o), n in st.triples.most_common(MAX_BARS)]
    tail = st.long_tail()
    head = (f": '{_clip(tail['head'], 40)}' is {tail['head_share']:.0%}; {tail['for_90']} "
            "predicate(s) cover 90 %") if tail["head"] else ""
    return [(f"Boxes per class ({sum(st.classes.values())})",
             st.classes.most_common(MAX_BARS)),
            (f"Relations per predicate ({sum(st.predicates.values())}){head}",
             st.predicates.most_common(MAX_BARS)),
            (f"Top (subject, predicate, object) triples of {len(st.triples)}", triples)]


def render_png(st: DatasetStats) -> bytes:
    title_font, font = _font(18), _font(13)
    sections = chart_sections(st)
    height = MARGIN * 2 + 40 + sum(34 + max(1, len(bars)) * (BAR_H + GAP) + 14
                                   for _t, bars in sections)
    img = Image.new("RGB", (WIDTH, height), "white")
    draw = ImageDraw.Draw(img)
    y = MARGIN
    draw.text((MARGIN, y), f"{st.labelled} of {st.images} images labelled, {st.verified} "
                           f"verified, {st.with_issues} with issues", fill="black",
              font=title_font)
    y += 40
    for (title, bars), colour in zip(sections, COLOURS, strict=True):
        draw.text((MARGIN, y), title, fill="black", font=font)
        y += 34
        top = max((n for _l, n in bars), default=1)
        span = WIDTH - LABEL_W - MARGIN * 2 - 50
        if not bars:
            draw.text((MARGIN, y), "none", fill=(120, 120, 120), font=font)
            y += BAR_H + GAP
        for label, count in bars:
            shown = _clip(label)
            draw.text((MARGIN, y + 2), shown, fill="black", font=font)
            x0 = MARGIN + LABEL_W
            draw.rectangle((x0, y, x0 + max(1, round(span * count / top)), y + BAR_H),
                           fill=colour)
            draw.text((x0 + round(span * count / top) + 6, y + 2), str(count), fill="black",
                      font=font)
            y += BAR_H + GAP
        y += 14
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


def write_png(st: DatasetStats, path: str) -> None:
    atomic_write_bytes(path, render_png(st))
