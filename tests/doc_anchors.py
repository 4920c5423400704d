"""The anchors of a Markdown page's headings, as GitHub makes them: lower case, punctuation
but ``-`` and ``_`` dropped, spaces as ``-``, a repeated heading's with ``-1``, ``-2`` …
(for the tests that check a page's links to a section land)."""

import re
from pathlib import Path


def heading_anchors(page: Path) -> set[str]:
    """Every heading anchor of the Markdown file ``page``."""
    found, seen = set(), {}
    for line in page.read_text().splitlines():
        if line.startswith("#"):
            slug = re.sub(r"[^\w\- ]", "", line.lstrip("#").strip().lower()).replace(" ", "-")
            count = seen.get(slug, 0)
            seen[slug] = count + 1
            found.add(slug if count == 0 else f"{slug}-{count}")
    return found
