#!/usr/bin/env python3
"""check_citation.py CITATION_CFF VERSION: the citation file is CFF 1.2.0 in the form GitHub and
Zenodo read (the keys CFF 1.2.0 requires, an entity or person for every author, a reference to the
paper the software implements) and names the build's version. Exit 1 naming each problem."""
import sys

import yaml

path, version = sys.argv[1], sys.argv[2]
with open(path, encoding="utf-8") as f:
    cff = yaml.safe_load(f)
problems = []


def need(cond, what):
    if not cond:
        problems.append(what)


need(isinstance(cff, dict), "the file is not a YAML mapping")
cff = cff if isinstance(cff, dict) else {}
need(cff.get("cff-version") == "1.2.0", f"cff-version is {cff.get('cff-version')!r}, not '1.2.0'")
for key in ("message", "title", "abstract"):
    need(isinstance(cff.get(key), str) and cff[key].strip(), f"{key} is missing or empty")
need(str(cff.get("version")) == version, f"version is {cff.get('version')!r}, the build's is {version!r}")


def persons_ok(authors, where):
    need(isinstance(authors, list) and authors, f"{where} is missing or empty")
    for k, a in enumerate(authors if isinstance(authors, list) else []):
        need(isinstance(a, dict) and (a.get("name") or a.get("family-names")),
             f"{where}[{k}] has neither name (an entity) nor family-names (a person)")


persons_ok(cff.get("authors"), "authors")
refs = cff.get("references") or []
papers = [r for r in refs if isinstance(r, dict) and r.get("type") == "article"]
need(any("sodium borohydride" in str(r.get("title", "")) for r in papers),
     "references lack the article on sodium borohydride")
for k, r in enumerate(papers):
    persons_ok(r.get("authors"), f"references[{k}].authors")
for p in problems:
    print(f"{path}: {p}")
sys.exit(1 if problems else 0)
