"""Check every internal link of a built HTML site: the target file exists, and so does its anchor.

``python tools/check_site_links.py docs/_build/html`` reads every ``.html`` file under the
folder, collects the ids (``id=`` on any element, ``name=`` on ``<a>``) each one defines, then
follows every ``href`` and ``src`` that is not external (no scheme such as ``https:``, not
``//host``): the file it names must exist inside the site (a folder stands for its
``index.html``), and a ``#fragment`` must be an id of that page. Prints one line per broken link
(``page: link (why)``) and exits 1 if there is any, 0 otherwise. External links are not followed
(``make test`` runs without a network).
"""

from __future__ import annotations

import argparse
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

__all__ = ["broken_links", "main"]

#: attributes that point somewhere, by tag
LINK_ATTRS = {"a": "href", "link": "href", "img": "src", "script": "src", "iframe": "src"}


class _Page(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.links: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        values = dict(attrs)
        if values.get("id"):
            self.ids.add(str(values["id"]))
        if tag == "a" and values.get("name"):
            self.ids.add(str(values["name"]))
        attr = LINK_ATTRS.get(tag)
        if attr and values.get(attr) is not None:
            self.links.append(str(values[attr]))


def _parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8", errors="replace"))
    page.close()
    return page


def _is_external(link: str) -> bool:
    parts = urlsplit(link)
    return bool(parts.scheme) or link.startswith("//")


def broken_links(site: Path) -> list[str]:
    """Every broken internal link of the HTML files under ``site``, as ``page: link (why)``."""
    site = site.resolve()
    pages = {p.resolve(): _parse(p) for p in sorted(site.rglob("*.html"))}
    if not pages:
        return [f"{site}: no HTML files (was the site built?)"]
    problems: list[str] = []
    for path, page in pages.items():
        where = path.relative_to(site)
        for link in page.links:
            if _is_external(link):
                continue
            parts = urlsplit(link)
            target = path if not parts.path else (path.parent / unquote(parts.path)).resolve()
            if target.is_dir():
                target = target / "index.html"
            if not target.is_relative_to(site):
                problems.append(f"{where}: {link} (points outside the site)")
                continue
            if not target.is_file():
                problems.append(f"{where}: {link} (no such file)")
                continue
            fragment = unquote(parts.fragment)
            if fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else _parse(target).ids
                if fragment not in ids:
                    problems.append(f"{where}: {link} (no anchor #{fragment} there)")
    return problems


def main(argv: list[str] | None = None) -> int:
    """Command-line entry: check the site folder given, print what is broken."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("site", type=Path, help="the built HTML folder")
    args = parser.parse_args(argv)
    if not args.site.is_dir():
        print(f"{args.site}: not a folder (build the site first)", file=sys.stderr)
        return 2
    problems = broken_links(args.site)
    for line in problems:
        print(line, file=sys.stderr)
    n = sum(1 for _ in args.site.rglob("*.html"))
    if problems:
        print(f"{len(problems)} broken internal link(s) in {n} pages", file=sys.stderr)
        return 1
    print(f"internal links: {n} pages, every link and anchor resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main())
