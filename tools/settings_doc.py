#!/usr/bin/python3
"""Writes docs/settings.md: every setting of a trial (`copo settings`: path, type, default,
range; the ranges are the fields' (min) and (max) options) with the meaning taken from the
comments of its field in proto/*.proto.

    /usr/bin/python3 tools/settings_doc.py build/bin/copo > docs/settings.md
"""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PROTO = os.path.join(HERE, "..", "proto")
MESSAGES = {"env": ("env_config.proto", "EnvConfig"),
            "algorithm": ("algorithm_config.proto", "AlgorithmConfig"),
            "": ("messages.proto", "TrialConfig")}


def comments(path, message):
    """field name -> its comment (the lines above it, and the one at its end)."""
    out, above, inside, depth, pending = {}, [], False, 0, ""
    for line in open(path):
        s = line.strip()
        # A field whose options go on over the next line: read it whole.
        if pending or (inside and re.match(r"(optional|required)\s", s) and ";" not in s):
            pending += " " + s
            if ";" not in s:
                continue
            s, pending = pending.strip(), ""
        if not inside:
            inside = s.startswith("message " + message + " ")
            continue
        depth += s.count("{") - s.count("}")
        if depth < 0:
            break
        if s.startswith("//"):
            above.append(s[2:].strip())
            continue
        m = re.match(r"(optional|required)\s+[\w.]+\s+(\w+)\s*=\s*\d+[^;]*;\s*(//\s*(.*))?", s)
        if m and depth == 0:
            text = " ".join(above + ([m.group(4)] if m.group(4) else []))
            out[m.group(2)] = text
        if not s.startswith("//"):
            above = []
    return out


def main():
    copo = sys.argv[1] if len(sys.argv) > 1 else "build/bin/copo"
    rows = subprocess.run([copo, "settings"], check=True, capture_output=True,
                          text=True).stdout.splitlines()
    docs = {k: comments(os.path.join(PROTO, f), m) for k, (f, m) in MESSAGES.items()}
    print("# Trial settings\n")
    print("Every setting of a trial, by the path that `copo train --set PATH=VALUE`, a `--config`")
    print("file (text proto, YAML or JSON with these names) and a sweep's `set:` and `grid:`")
    print("take. The defaults are those of a trial with nothing set; `copo train` fills the")
    print("scenario's own values where a default says 0, and writes every setting to")
    print("`params.txtpb`. `copo settings` prints this list. Made by `tools/settings_doc.py`.\n")
    print("Two settings profiles set the learning settings at once, under everything else:")
    print("`copo train --settings paper` (the paper's text: these defaults) or `--settings")
    print("reference` (the CoPO repository's scripts), or `settings:` in a sweep or experiment")
    print("profile; the files are `profiles/paper.txtpb` and `profiles/reference.txtpb`, and")
    print("docs/spec.md 2.5 says where each reference value comes from.\n")
    print("A number's range is inclusive where written `lo .. hi`; a round bracket in `(0, 1]`")
    print("leaves that end out. `copo train`, the sweeps and the Python envs refuse a value")
    print("outside it, naming the setting and the range; a scenario's spawn capacity bounds")
    print("`env.num_agents` further.\n")
    print("| setting | type | default | range | meaning |")
    print("|---|---|---|---|---|")
    for row in rows:
        path, kind, default, bounds = row.split("\t")
        prefix, _, name = path.rpartition(".")
        meaning = docs.get(prefix, {}).get(name, "").replace("|", "\\|")
        bounds = f"`{bounds}`" if bounds else ""
        print(f"| `{path}` | {kind} | `{default}` | {bounds} | {meaning} |")


if __name__ == "__main__":
    main()
