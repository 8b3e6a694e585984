#!/usr/bin/env python3
"""Validates softplan's JSON outputs against their schemas in docs/schemas/.

Usage: check_json_schema.py [--allow-none] PATH...
PATHs are files, or folders searched for report.json / compare.json.
Each report.json is checked against report.schema.json, each compare.json against
compare.schema.json. Prints one line per violation; exits 1 if there is any, 2 if a file is
missing or no output was found (unless --allow-none).
"""
import json
import pathlib
import sys

import jsonschema

SCHEMAS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "schemas"
KINDS = {"report.json": "report.schema.json", "compare.json": "compare.schema.json"}


def outputs(paths):
    for arg in paths:
        path = pathlib.Path(arg)
        if path.is_dir():
            yield from sorted(p for p in path.rglob("*.json") if p.name in KINDS)
        else:
            yield path


def main(argv):
    allow_none = "--allow-none" in argv
    argv = [a for a in argv if a != "--allow-none"]
    validators = {}
    for name, schema_file in KINDS.items():
        schema = json.loads((SCHEMAS / schema_file).read_text())
        jsonschema.Draft202012Validator.check_schema(schema)
        validators[name] = jsonschema.Draft202012Validator(schema)
    problems = 0
    checked = 0
    for path in outputs(argv[1:]):
        if path.name not in validators or not path.is_file():
            print(f"{path}: not a report.json or compare.json file")
            return 2
        document = json.loads(path.read_text(encoding="utf-8"))
        for error in validators[path.name].iter_errors(document):
            where = "/".join(str(p) for p in error.absolute_path) or "(top)"
            message = error.message if len(error.message) <= 200 else error.message[:200] + " …"
            print(f"{path}: {where}: {message}")
            problems += 1
        checked += 1
    if checked == 0 and not allow_none:
        print("no report.json or compare.json found")
        return 2
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
