#!/usr/bin/env python3
"""Checks that every cpp and cmake code block of a document, and every sh block that names its file,
is an excerpt of the files named in the comment before it (<!-- excerpt: path [path...] -->): each
non-blank line of the block, blanks at either end ignored, is a line of one of those files, in the
files' order when there is one. (An unmarked sh block is a command to type, not an excerpt.)

    check_doc_excerpts.py <repository root> <document.md>...
"""
import os
import re
import sys

root = sys.argv[1]
failures = 0
for doc in sys.argv[2:]:
    lines = open(doc, encoding="utf-8").read().split("\n")
    files = None
    i = 0
    while i < len(lines):
        m = re.match(r"\s*<!-- excerpt: (.+?) -->\s*$", lines[i])
        if m:
            files = m.group(1).split()
            i += 1
            continue
        fence = re.match(r"\s*(```|~~~)\s*([\w+-]*)", lines[i])
        if not fence:
            if lines[i].strip():
                files = None if not lines[i].startswith("<!--") else files
            i += 1
            continue
        lang, start = fence.group(2).lower(), i + 1
        lang = {"c++": "cpp", "cxx": "cpp", "bash": "sh", "shell": "sh"}.get(lang, lang)
        end = start
        while end < len(lines) and not re.match(r"\s*(```|~~~)\s*$", lines[end]):
            end += 1
        block = [l.strip() for l in lines[start:end] if l.strip()]
        if lang in ("cpp", "cmake") or (lang == "sh" and files):
            where = "%s:%d" % (doc, start)
            if not files:
                print("%s: a %s block without an excerpt comment" % (where, lang))
                failures += 1
            else:
                sources = []
                for f in files:
                    path = os.path.join(root, f)
                    if not os.path.exists(path):
                        print("%s: %s does not exist" % (where, f))
                        failures += 1
                        continue
                    sources.append([l.strip() for l in open(path, encoding="utf-8").read().split("\n")])
                last = [-1] * len(sources)
                for b in block:
                    hit = False
                    for k, src in enumerate(sources):
                        for j in range(last[k] + 1, len(src)):
                            if src[j] == b:
                                last[k] = j
                                hit = True
                                break
                        if hit:
                            break
                    if not hit:
                        print("%s: not in %s (or out of order): %s" % (where, " ".join(files), b))
                        failures += 1
        files = None
        i = end + 1
if failures:
    print("%d excerpt line(s) do not match their files" % failures)
    sys.exit(1)
print("every excerpt matches its file")
