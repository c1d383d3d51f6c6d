#!/usr/bin/env python3
"""Checks the target graph against the layering rules (README "Layout") and
prints it as a list of arrows.

    tools/check_layers.py SOURCE_DIR [--arrows]

With --arrows it prints the list; without, it also checks that README.md's
layout section holds that same list, so the README cannot go stale.

Configures SOURCE_DIR in a scratch directory with `cmake --graphviz` (so a
build tree in use is left alone) and, over the usvtune library targets,
checks what each reaches through its links (transitively): no io, core,
analysis or tuning target reaches Ceres; no core or io target reaches NLopt
except io_tuning; the runtime (the embeddable controller, at the bottom of
the layers) links nothing at all and its C API only the runtime; estimation reaches only Eigen and the
runtime; no target links the `usvtune` executable. Exit 1 naming every broken rule."""
import os
import re
import subprocess
import sys
import tempfile


def read_graph(source_dir):
    with tempfile.TemporaryDirectory() as tmp:
        dot = os.path.join(tmp, "g.dot")
        subprocess.run(["cmake", "-S", source_dir, "-B", os.path.join(tmp, "build"),
                        "-DUSVTUNE_BUILD_TESTS=OFF", "-DUSVTUNE_BUILD_BENCHMARKS=OFF",
                        "--graphviz=" + dot], check=True, stdout=subprocess.DEVNULL)
        text = open(dot).read()
    names = {}
    for node, label in re.findall(r'"(node\d+)" \[ label = "([^"]*)"', text):
        names[node] = label.split("\\n")[0]
    edges = {}
    for a, b in re.findall(r'"(node\d+)" -> "(node\d+)"', text):
        edges.setdefault(names[a], set()).add(names[b])
    return set(names.values()), edges


def reach(edges, start):
    seen, todo = set(), [start]
    while todo:
        for n in edges.get(todo.pop(), ()):
            if n not in seen:
                seen.add(n)
                todo.append(n)
    return seen


def main():
    args = [a for a in sys.argv[1:] if a != "--arrows"]
    if len(args) != 1 or not os.path.isdir(args[0]):
        sys.exit("usage: tools/check_layers.py SOURCE_DIR [--arrows] (SOURCE_DIR: the usvtune "
                 "checkout, e.g. `tools/check_layers.py .`)")
    nodes, edges = read_graph(args[0])
    libs = sorted(n for n in nodes if n.startswith("usvtune_"))
    part = {lib: lib[len("usvtune_"):] for lib in libs}
    core = {"text", "model", "estimation", "control", "sim"}
    errors = []
    for lib in libs:
        p, r = part[lib], reach(edges, lib)
        ceres = any(n.startswith("Ceres::") for n in r)
        nlopt = any(n.startswith("NLopt::") for n in r)
        if ceres and (p in core or p.startswith("io") or p in {"analysis", "tuning"}):
            errors.append(f"{lib} reaches Ceres")
        if nlopt and (p in core or (p.startswith("io") and p != "io_tuning")):
            errors.append(f"{lib} reaches NLopt")
        if p == "runtime_c" and r - {"usvtune_runtime"}:
            errors.append(f"{lib} links more than the runtime: {sorted(r)}")
        if p == "runtime" and r:
            errors.append(f"{lib} links something, the runtime must link nothing: {sorted(r)}")
        if p == "estimation" and r - {"Eigen3::Eigen", "usvtune_runtime"}:
            errors.append(f"{lib} links more than Eigen and the runtime: {sorted(r)}")
    # (The CLI tests depend on the executable to run it; they link no part of it.)
    for n in libs:
        if "usvtune" in reach(edges, n):
            errors.append(f"{n} links the usvtune executable")
    lines = []
    for lib in libs:
        own = sorted(part.get(d, d) for d in edges.get(lib, ()))
        lines.append(f"- {part[lib]} → {', '.join(own) or '(header only, nothing)'}")
    if "--arrows" in sys.argv:
        print("\n".join(lines))
    else:
        readme = open(os.path.join(sys.argv[1], "README.md"), encoding="utf-8").read()
        if "\n".join(lines) not in readme:
            errors.append("README.md's target graph differs from this one (update it with --arrows):\n"
                          + "\n".join(lines))
    for e in errors:
        print("check_layers: " + e, file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
