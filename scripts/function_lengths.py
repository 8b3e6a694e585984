#!/usr/bin/env python3
"""Lists C++ function bodies longer than a limit, and fails when one has no stated reason.

A function's length is the count of lines from the line of its opening brace's declaration to its
closing brace, both included. A function may be longer than the limit when the line directly
above its declaration (or above its leading comment block) is a comment starting with
`// long:` that says why. Lambdas and blocks nested inside a function count towards the function
that holds them.

Usage: function_lengths.py [--limit N] [--list] PATH...
  PATH: files or folders (searched for *.cpp, *.hpp, *.h). Exit status 1 when a function over
  the limit has no reason, 0 otherwise; --list prints every function over the limit.
"""
import argparse
import pathlib
import re
import sys

CONTROL_WORDS = {"if", "for", "while", "switch", "catch", "return", "sizeof", "alignof",
                 "decltype", "static_assert", "noexcept", "requires"}
QUALIFIERS = re.compile(r"(\s*(const|noexcept|override|final|mutable|&&|&|volatile)\b\s*"
                        r"(\([^()]*\))?)*\s*$")


def strip_code(text):
    """Blanks comments, string and character literals, keeping line breaks and columns."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")  # digit separator, as in 1'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + (c if j < n else ""))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def is_function_head(head):
    """True when the text before a '{' ends like a function declarator (not a lambda)."""
    head = head.rstrip()
    # Constructor initialiser lists: `X::X(...) : a_(..), b_{..}` end in ')' or '}' too, so cut
    # back to the declarator: the first ')' followed by ':' that is not '::'.
    m = re.search(r"\)\s*:(?!:)", head)
    if m:
        head = head[:m.start() + 1]
    head = re.sub(r"->\s*[\w:<>,\s*&]+$", "", head)  # trailing return type
    head = QUALIFIERS.sub("", head)
    if not head.endswith(")"):
        return False
    depth, k = 0, len(head) - 1
    while k >= 0:
        if head[k] == ")":
            depth += 1
        elif head[k] == "(":
            depth -= 1
            if depth == 0:
                break
        k -= 1
    before = head[:k].rstrip()
    if before.endswith("]") or before.endswith(">") and before.rstrip(">").endswith("]"):
        return False  # lambda
    name = re.search(r"([~\w:]+|operator\s*[^\s\w]+)\s*$", before)
    if not name:
        return False
    word = name.group(1).split("::")[-1]
    return word not in CONTROL_WORDS


def functions(path):
    """Yields (name line, first line, last line) of each outermost function body in a file."""
    raw = path.read_text(encoding="utf-8", errors="replace")
    code = strip_code(raw)
    lines_before = [0]
    for ch in code:
        lines_before.append(lines_before[-1] + (ch == "\n"))
    depth = 0
    stack = []  # (is_function, start offset)
    inside_function = 0
    last_boundary = 0
    for i, ch in enumerate(code):
        if ch == "{":
            head = code[last_boundary:i]
            func = inside_function == 0 and is_function_head(head)
            if func:
                decl = head.strip()
                start = last_boundary + (len(head) - len(head.lstrip()))
                inside_function += 1
                stack.append((True, start, decl))
            else:
                stack.append((False, i, ""))
            depth += 1
            last_boundary = i + 1
        elif ch == "}":
            if not stack:
                continue
            func, start, decl = stack.pop()
            depth -= 1
            if func:
                inside_function -= 1
                yield decl, lines_before[start] + 1, lines_before[i] + 1
            last_boundary = i + 1
        elif ch in ";":
            last_boundary = i + 1
        elif ch == ":" and inside_function == 0:
            # `public:` and friends end a head; `a::b` does not.
            if not (i + 1 < len(code) and code[i + 1] == ":") and not (i > 0 and code[i - 1] == ":"):
                prev = code[last_boundary:i].strip()
                if prev in ("public", "private", "protected"):
                    last_boundary = i + 1


def has_reason(raw_lines, first_line):
    """True when a `// long:` comment stands directly above the declaration or its comments."""
    k = first_line - 2
    while k >= 0:
        text = raw_lines[k].strip()
        if text.startswith("// long:"):
            return True
        if text.startswith("//") or text.startswith("template") or text.startswith("["):
            k -= 1
            continue
        return False
    return False


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--limit", type=int, default=80)
    parser.add_argument("--list", action="store_true")
    parser.add_argument("paths", nargs="+")
    args = parser.parse_args()
    files = []
    for p in map(pathlib.Path, args.paths):
        if p.is_dir():
            files += sorted(q for q in p.rglob("*") if q.suffix in (".cpp", ".hpp", ".h"))
        else:
            files.append(p)
    unexplained = 0
    for f in files:
        raw_lines = f.read_text(encoding="utf-8", errors="replace").splitlines()
        for decl, first, last in functions(f):
            length = last - first + 1
            if length <= args.limit:
                continue
            reason = has_reason(raw_lines, first)
            name = " ".join(decl.split())[:90]
            if args.list or not reason:
                print(f"{f}:{first}: {length} lines{'' if reason else ' (no reason)'}: {name}")
            unexplained += not reason
    if unexplained:
        print(f"{unexplained} function(s) over {args.limit} lines without a `// long:` reason")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
