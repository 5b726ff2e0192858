"""Write a benchmark's table into the docs page that shows it, between its two markers.

A page holds ``<!-- begin: NAME -->`` and ``<!-- end: NAME -->`` on lines of their own; a
benchmark run with ``--docs PAGE.md`` replaces what is between them with its table (so the
lead's re-run on a quiet machine is one command, and the page says which one made it).
"""

from __future__ import annotations

import sys
from pathlib import Path


def _split(page: Path, name: str) -> tuple[str, str, str, str]:
    begin, end = f"<!-- begin: {name} -->", f"<!-- end: {name} -->"
    content = page.read_text(encoding="utf-8")
    if content.count(begin) != 1 or content.count(end) != 1 \
            or content.index(begin) > content.index(end):
        raise ValueError(f"{page}: needs one line {begin} and one line {end} after it")
    head, rest = content.split(begin, 1)
    _, tail = rest.split(end, 1)
    return head, begin, end, tail


def check_block(page: Path, name: str) -> None:
    """Fail before any work if ``page`` has no block ``name`` (nothing half written): one
    line naming ``--docs`` and what is missing, exit status 2, no traceback."""
    try:
        _split(page, name)
    except (OSError, ValueError) as error:
        print(f"--docs: {error}", file=sys.stderr)
        raise SystemExit(2) from None


def replace_block(page: Path, name: str, text: str) -> None:
    """Put ``text`` between ``page``'s markers ``name`` (ValueError if they are missing)."""
    head, begin, end, tail = _split(page, name)
    page.write_text(f"{head}{begin}\n{text.strip()}\n{end}{tail}", encoding="utf-8")


def write_blocks(page: Path | None, blocks: dict[str, str]) -> None:
    """With ``--docs PAGE`` given (``page`` not None): each of ``blocks`` (name: text) into
    its place on the page, then say which page was written."""
    if page is None:
        return
    for name, text in blocks.items():
        replace_block(page, name, text)
    print(f"{'tables' if len(blocks) > 1 else 'table'}: {page}")
