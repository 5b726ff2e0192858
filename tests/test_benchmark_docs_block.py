"""The benchmarks' docs blocks (benchmarks/docs_block.py): a page without the block is
refused before any work, in one line, and a block is replaced between its markers only."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

import docs_block  # noqa: E402


def test_a_page_without_the_block_is_refused_in_one_line(tmp_path, capsys):
    page = tmp_path / "page.md"
    page.write_text("# A page\n\nno markers here\n", encoding="utf-8")
    for missing in (page, tmp_path / "absent.md"):
        with pytest.raises(SystemExit) as stopped:
            docs_block.check_block(missing, "table")
        assert stopped.value.code == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("--docs: ")
    assert page.read_text(encoding="utf-8") == "# A page\n\nno markers here\n"  # untouched


def test_a_block_is_replaced_between_its_markers(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("before\n<!-- begin: t -->\nold\n<!-- end: t -->\nafter\n",
                    encoding="utf-8")
    docs_block.check_block(page, "t")
    docs_block.replace_block(page, "t", "| new |\n")
    assert page.read_text(encoding="utf-8") == (
        "before\n<!-- begin: t -->\n| new |\n<!-- end: t -->\nafter\n")
