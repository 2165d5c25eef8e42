"""Generated blocks in the docs: the text between <!-- generated:NAME --> and
<!-- /generated:NAME --> in a Markdown file is replaced by what a script computed from a
case's outputs, so that no number there goes stale by hand. And where a figure goes: a
figure of runs that have not all finished never replaces the documentation's."""
import math
import os
import sys


def generated(md_path, name, text):
    """Replaces the block NAME of md_path (written atomically); prints the text if the file is absent."""
    if not os.path.exists(md_path):
        print(text)
        return
    md = open(md_path).read()
    begin, end = f"<!-- generated:{name} -->", f"<!-- /generated:{name} -->"
    if begin not in md or end not in md:
        sys.exit(f"{md_path} has no {begin} ... {end} block")
    a, b = md.index(begin) + len(begin), md.index(end)
    md = md[:a] + "\n" + text.rstrip() + "\n" + md[b:]
    tmp = md_path + ".tmp"
    open(tmp, "w").write(md)
    os.replace(tmp, md_path)


def figure_path(name, complete, docs, partial_dir, to_docs=False):
    """docs/NAME when every run of the figure has finished (or to_docs), else partial_dir/NAME
    (saying so): a partial figure does not overwrite the documentation's."""
    d = docs if complete or to_docs else partial_dir
    os.makedirs(d, exist_ok=True)
    if d != docs:
        print(f"{name}: not every run has finished; written to {d}")
    return os.path.join(d, name)


def fmt_ohm(v):
    """A resistance for a table: 3 significant digits, 'open' for an open circuit, '—' for none."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if math.isinf(v):
        return "open"
    return f"{v:.3g}"
