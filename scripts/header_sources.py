#!/usr/bin/env python3
"""Checks that every header declaring out-of-line functions has a source of the same name.

A header L/N.hpp that declares a function or method without a body is implemented in N.cpp:
include/softplan/L/N.hpp in src/L/N.cpp, src/.../N.hpp beside it, render/include/softplan/render/
N.hpp in render/src/N.cpp. Header-only headers (types, inline and constexpr functions) need none.

Usage: header_sources.py ROOT   (exit 1 listing each header without its source)
"""
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from function_lengths import strip_code  # noqa: E402

SCOPE_HEAD = re.compile(r"\b(namespace|struct|class|union)\b[^;(){}]*$|\benum\b")
DECLARATOR_END = re.compile(r"\)\s*(const\s*)?(noexcept\s*)?(override\s*|final\s*)*;$")
NOT_FUNCTION = re.compile(r"^\s*(using|typedef|friend|static_assert|return)\b|=\s*(0|default|"
                          r"delete)\s*;$|^\s*(inline\s+)?constexpr\b|^\s*template\b")


def out_of_line_declarations(path):
    """The function declarations without a body at namespace or class scope, as text."""
    code = strip_code(path.read_text(encoding="utf-8"))
    code = re.sub(r"^\s*#.*$", "", code, flags=re.M)
    stack = []
    start = 0
    found = []
    for i, ch in enumerate(code):
        if ch == "{":
            head = code[start:i]
            stack.append("scope" if SCOPE_HEAD.search(head) else "body")
            start = i + 1
        elif ch == "}":
            if stack:
                stack.pop()
            start = i + 1
        elif ch == ";":
            if all(s == "scope" for s in stack):
                stmt = " ".join(code[start:i + 1].split())
                stmt = re.sub(r"^(public|private|protected)\s*:\s*", "", stmt)
                if DECLARATOR_END.search(stmt) and not NOT_FUNCTION.search(stmt):
                    before_paren = stmt.split("(", 1)[0]
                    if "=" not in before_paren:
                        found.append(stmt)
            start = i + 1
        elif ch == ":" and code[i - 1:i + 1] != "::" and code[i:i + 2] != "::":
            if re.search(r"\b(public|private|protected)\s*$", code[start:i]):
                start = i + 1
    return found


def expected_source(root, header):
    rel = header.relative_to(root)
    parts = rel.parts
    if parts[:2] == ("include", "softplan"):
        return root / "src" / pathlib.Path(*parts[2:]).with_suffix(".cpp")
    if parts[:3] == ("render", "include", "softplan"):
        return root / "render" / "src" / (header.stem + ".cpp")
    return header.with_suffix(".cpp")


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    headers = sorted(list((root / "include").rglob("*.hpp")) + list((root / "src").rglob("*.hpp"))
                     + list((root / "render").rglob("*.hpp")))
    missing = 0
    for h in headers:
        decls = out_of_line_declarations(h)
        source = expected_source(root, h)
        if decls and not source.exists():
            missing += 1
            print(f"{h.relative_to(root)}: no {source.relative_to(root)} for "
                  f"{len(decls)} declaration(s), e.g. `{decls[0][:80]}`")
    if missing:
        print(f"{missing} header(s) without a source of the same name")
        return 1
    print(f"{len(headers)} headers: each one that declares functions has its source")
    return 0


if __name__ == "__main__":
    sys.exit(main())
