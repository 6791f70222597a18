#!/usr/bin/env python3
"""Offline dependency policy check (what cargo-deny's licences/sources/bans checks do).

Reads `cargo metadata` (no network: the lock file must already be resolved and the
crates fetched, as they are after any build) and fails, naming each offender, when
  - a package comes from anywhere but crates.io or this workspace (a git source, or a
    path dependency outside the repository);
  - a package's licence expression cannot be satisfied with the permissive licences in
    ALLOWED (SPDX: OR needs one side, AND both, `A/B` is read as `A OR B`);
  - a crate is in the build at two or more versions and is not in DUPLICATES, with the
    reason it must stay;
  - docs/dependencies.md (the listed licences of every dependency) is not what this
    script writes (`--write` regenerates it).

Usage: scripts/check_deps.py [--write]     (exit 0: clean; 1: a finding; 2: cannot run)
"""

import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIST = os.path.join(ROOT, "docs", "dependencies.md")

ALLOWED = {
    "MIT", "MIT-0", "Apache-2.0", "BSD-2-Clause", "BSD-3-Clause", "ISC", "Zlib",
    "Unlicense", "0BSD", "CC0-1.0", "BSL-1.0", "Unicode-3.0", "Unicode-DFS-2016",
    "LLVM-exception",
}

# crate -> why two versions stay (every other crate must be in the build once)
DUPLICATES = {
    "thiserror": "apriltag 0.4 and clarabel 0.11 are on thiserror 1; our crates on 2",
    "thiserror-impl": "thiserror's derive, as thiserror",
    "rand": "rand 0.10 comes with lopdf 0.42 (pdf-extract, tests only); our simulations "
    "stay on rand 0.8 so that seeded outputs stay byte-identical",
    "rand_core": "as rand",
    "getrandom": "as rand (0.2 under rand 0.8; 0.4 under tempfile and rand 0.10)",
    "syn": "derive_builder (clarabel) is on syn 1, bytemuck_derive (fonts) on syn 3",
    "bitflags": "bitflags 1 in older image/font crates, 2 elsewhere",
    "cpufeatures": "transitive (hashing crates at two semver ranges)",
    "hashbrown": "indexmap and the font crates pin different ranges",
    "itertools": "criterion 0.5 (benches) is on 0.10; clang-sys/bindgen on 0.11",
    "kurbo": "svgtypes 0.15 (usvg) is on 0.11; the font stack on 0.13",
    "miniz_oxide": "png 0.17 (tiny-skia) is on 0.8; flate2 on 0.9",
    "nom": "matfile 0.5 is on nom 7; pdf-extract's lopdf (tests only) on 8",
    "darling": "clarabel's derive_builder 0.11 is on darling 0.14; mcap's enumset_derive on 0.21",
    "darling_core": "as darling",
    "darling_macro": "as darling",
    "strsim": "darling 0.14 (clarabel's derive_builder) is on 0.10; clap on 0.11",
}


def spdx_ok(expr: str) -> bool:
    """True when the SPDX expression can be satisfied with ALLOWED licences."""
    tokens = re.findall(r"\(|\)|[^\s()]+", expr.replace("/", " OR "))
    pos = 0

    def peek():
        return tokens[pos] if pos < len(tokens) else None

    def take():
        nonlocal pos
        pos += 1
        return tokens[pos - 1]

    def primary():
        if peek() == "(":
            take()
            v = disj()
            if take() != ")":
                raise ValueError("unbalanced parentheses")
            return v
        name = take()
        ok = name.rstrip("+") in ALLOWED
        if peek() == "WITH":
            take()
            exc = take()
            ok = ok and exc in ALLOWED
        return ok

    def conj():
        v = primary()
        while peek() == "AND":
            take()
            v = primary() and v
        return v

    def disj():
        v = conj()
        while peek() == "OR":
            take()
            v = conj() or v
        return v

    v = disj()
    if pos != len(tokens):
        raise ValueError(f"unexpected {tokens[pos]!r}")
    return v


def host_triple():
    """The target this machine builds for (rustc -vV), so that other platforms' crates
    (windows-sys, ...) are left out."""
    try:
        out = subprocess.run(["rustc", "-vV"], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"check_deps: rustc -vV failed: {e}", file=sys.stderr)
        sys.exit(2)
    for line in out.splitlines():
        if line.startswith("host: "):
            return line[len("host: "):].strip()
    print("check_deps: rustc -vV printed no host line", file=sys.stderr)
    sys.exit(2)


def cargo(args, what):
    """`cargo ARGS --offline`; when a crate is not on this machine yet (a fresh machine that
    has not built everything), the same without --offline, said on stderr."""
    for extra in (["--offline"], []):
        try:
            return subprocess.run(["cargo", *args, *extra], cwd=ROOT, check=True,
                                  capture_output=True, text=True).stdout
        except OSError as e:
            print(f"check_deps: {what} failed: {e}", file=sys.stderr)
            sys.exit(2)
        except subprocess.CalledProcessError as e:
            if extra and ("offline" in e.stderr or "download" in e.stderr):
                print(f"check_deps: {what}: crates missing offline, fetching them",
                      file=sys.stderr)
                continue
            print(f"check_deps: {what} failed: {e.stderr.strip()}", file=sys.stderr)
            sys.exit(2)
    sys.exit(2)


def built_packages():
    """(name, version) of every crate this machine compiles for the workspace with all
    features, tests and benches: cargo tree resolves features as a build does (cargo
    metadata's resolve also holds optional dependencies no feature turns on)."""
    out = cargo(["tree", "--workspace", "--all-features", "-e", "normal,build,dev",
                 "--prefix", "none", "--format", "{p}"], "cargo tree")
    built = set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[1].startswith("v"):
            built.add((parts[0], parts[1][1:]))
    return built


def metadata():
    out = cargo(["metadata", "--format-version", "1", "--all-features",
                 "--filter-platform", host_triple()], "cargo metadata")
    return json.loads(out)


def main():
    m = metadata()
    members = set(m["workspace_members"])
    in_build = built_packages()
    findings = []
    rows = []
    versions = {}
    packages = [p for p in m["packages"]
                if p["id"] in members or (p["name"], p["version"]) in in_build]
    for p in sorted(packages, key=lambda p: (p["name"], p["version"])):
        if p["id"] in members:
            path = os.path.dirname(p["manifest_path"])
            if not os.path.abspath(path).startswith(ROOT + os.sep):
                findings.append(f"{p['name']}: workspace member outside the repository")
            continue
        src = p.get("source") or ""
        if not src.startswith("registry+https://github.com/rust-lang/crates.io-index"):
            findings.append(
                f"{p['name']} {p['version']}: source {src or 'a path outside the workspace'} "
                "(only crates.io and this workspace are allowed)"
            )
        lic = p.get("license")
        if not lic:
            findings.append(f"{p['name']} {p['version']}: no SPDX licence expression")
        else:
            try:
                if not spdx_ok(lic):
                    findings.append(f"{p['name']} {p['version']}: licence {lic!r} not allowed")
            except (ValueError, IndexError) as e:
                findings.append(f"{p['name']} {p['version']}: licence {lic!r} unreadable: {e}")
        versions.setdefault(p["name"], []).append(p["version"])
        rows.append(f"| {p['name']} | {p['version']} | {lic or '-'} |")
    for name, vs in sorted(versions.items()):
        if len(vs) > 1 and name not in DUPLICATES:
            findings.append(
                f"{name}: {len(vs)} versions ({', '.join(vs)}); add the reason to DUPLICATES "
                "in scripts/check_deps.py or unify them"
            )
    for name in sorted(DUPLICATES):
        if len(versions.get(name, [])) < 2:
            findings.append(f"{name}: listed in DUPLICATES but in the build once: remove it")

    text = (
        "# Dependencies and their licences\n\n"
        "Every crate in Cargo.lock that is not part of this workspace (all features, "
        "tests and benches included), all from crates.io. Written by "
        "`python3 scripts/check_deps.py --write`; `make test` checks that this list is "
        "current, that each licence is permissive and that no crate is in the build twice "
        "without a reason (scripts/check_deps.py, DUPLICATES).\n\n"
        f"{len(rows)} crates.\n\n| crate | version | licence |\n|---|---|---|\n"
        + "\n".join(rows) + "\n"
    )
    if "--write" in sys.argv[1:]:
        tmp = LIST + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, LIST)
    else:
        try:
            with open(LIST) as f:
                current = f.read()
        except OSError:
            current = None
        if current != text:
            findings.append(
                "docs/dependencies.md is not the current list: run "
                "`python3 scripts/check_deps.py --write`"
            )
    for f in findings:
        print(f"check_deps: {f}", file=sys.stderr)
    if findings:
        sys.exit(1)
    print(f"check_deps: {len(rows)} crates from crates.io, licences permissive, "
          f"{sum(1 for v in versions.values() if len(v) > 1)} crates at two versions "
          "(each with its reason)")


if __name__ == "__main__":
    main()
