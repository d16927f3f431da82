"""A case's docstring as the prose of its page: paragraphs at blank lines and at lines
that open on a label (``Physics:``, ``Reference:``), bullet lists
at lines that start with ``*`` or ``-``, a leading ``Label:`` in bold, and the
reStructuredText marks of the docstrings (double back-quotes, ``:func:`` and the like,
``*emphasis*``) as HTML; everything else is escaped."""

from __future__ import annotations

import re

from markupsafe import Markup, escape

ROLE = re.compile(r":(?:func|mod|class|meth|data|attr):`~?([^`]+)`")
CODE = re.compile(r"``([^`]+)``")
EMPHASIS = re.compile(r"(?<![\w*])\*([^*\s][^*]*?)\*(?![\w*])")
LABEL = re.compile(r"^([A-Z][A-Za-z -]{1,30}):\s")
BULLET = re.compile(r"^\s*[*-]\s+")


def inline(text: str) -> str:
    """One paragraph's text as HTML: code, roles and emphasis marked, the rest escaped."""
    out = str(escape(text))
    out = ROLE.sub(lambda m: f"<code>{m.group(1)}</code>", out)
    out = CODE.sub(lambda m: f"<code>{m.group(1)}</code>", out)
    out = EMPHASIS.sub(lambda m: f"<em>{m.group(1)}</em>", out)
    return LABEL.sub(lambda m: f"<b>{m.group(1)}:</b> ", out)


def _blocks(doc: str) -> list:
    """The docstring's paragraphs and lists: [("p", text) or ("ul", [item, ...])]."""
    out = []
    for chunk in re.split(r"\n\s*\n", doc.strip()):
        lines = chunk.splitlines()
        if any(BULLET.match(line) for line in lines):
            items, head = [], []
            for line in lines:
                if BULLET.match(line):
                    items.append(BULLET.sub("", line))
                elif items:
                    items[-1] += " " + line.strip()
                else:
                    head.append(line.strip())
            if head:
                out.append(("p", " ".join(head)))
            out.append(("ul", items))
        else:
            out += [("p", text) for text in _labelled(lines)]
    return out


def _labelled(lines: list) -> list:
    """A paragraph's lines joined, a new paragraph at each line opening on a label."""
    paragraphs = []
    for line in lines:
        if not paragraphs or LABEL.match(line.strip()):
            paragraphs.append(line.strip())
        else:
            paragraphs[-1] += " " + line.strip()
    return paragraphs


def prose(doc: str) -> Markup:
    """The docstring ``doc`` as HTML paragraphs and lists."""
    html = []
    for kind, body in _blocks(doc):
        if kind == "p":
            html.append(f"<p>{inline(body)}</p>")
        else:
            html.append("<ul>" + "".join(f"<li>{inline(i)}</li>" for i in body) + "</ul>")
    return Markup("\n".join(html))
