"""Generated blocks in the docs: the text between <!-- generated:NAME --> and
<!-- /generated:NAME --> in a Markdown file is replaced by what a script computed from a
case's outputs, so that no number there goes stale by hand."""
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
