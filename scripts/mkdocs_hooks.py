"""MkDocs hooks (mkdocs.yml: hooks): the pages of docs/ link to files beside docs/ as the
repository has them (``../config/README.md``), which a site built from docs/ alone does not
hold. Here config/README.md becomes the site's page ``config.md``, every link into docs/
or to that page is pointed at the site's page, and a link to any other file of the
repository, or to a page left out of the site (``exclude_docs``: docs/prototypes/), is kept
as its text and the file's path; a link to nothing is left for MkDocs to report, so that
`mkdocs build --strict` fails on it."""

from __future__ import annotations

import posixpath
import re
from pathlib import Path

from mkdocs.structure.files import File

REPO = Path(__file__).resolve().parents[1]
DOCS = "docs/"
# files outside docs/ that the site holds: repository path -> the site's page
EXTRA_PAGES = {"config/README.md": "config.md"}
LINK = re.compile(r"(!?)\[([^\]]*)\]\(([^)\s]+)\)")


def on_files(files, config):
    for path, uri in EXTRA_PAGES.items():
        files.append(File.generated(config, uri, abs_src_path=str(REPO / path)))
    return files


def repository_path(src_uri: str) -> str:
    """The repository path of a page of the site."""
    pages = {uri: path for path, uri in EXTRA_PAGES.items()}
    return pages.get(src_uri, DOCS + src_uri)


def site_uri(path: str) -> str | None:
    """The site's page of a repository path, or None when the site does not hold it."""
    if path.startswith(DOCS):
        return path[len(DOCS) :]
    return EXTRA_PAGES.get(path)


def _included(file) -> bool:
    return file is not None and not file.inclusion.is_excluded()


def on_page_markdown(markdown, page, config, files):
    here = posixpath.dirname(repository_path(page.file.src_uri))
    page_dir = posixpath.dirname(page.file.src_uri)

    def relink(match):
        image, text, target = match.groups()
        if re.match(r"[a-z]+:|#", target):  # a URL, or an anchor of this page
            return match[0]
        path, _, anchor = target.partition("#")
        resolved = posixpath.normpath(posixpath.join(here, path))
        uri = site_uri(resolved)
        held = uri is not None and _included(files.get_file_from_path(uri))
        if not held and (REPO / resolved).exists():  # a file the site does not hold
            return f"{text} (the repository's `{resolved}`)"
        if uri is None:  # nothing there: left for MkDocs to report
            return match[0]
        link = posixpath.relpath(uri, page_dir or ".") + (f"#{anchor}" if anchor else "")
        return f"{image}[{text}]({link})"

    return LINK.sub(relink, markdown)
