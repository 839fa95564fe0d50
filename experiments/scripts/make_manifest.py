#!/usr/bin/env python3
"""Writes manifest.json for one experiments/run_all.sh result folder, or compares two.

  make_manifest.py --results DIR [--build-dir DIR] [--quick]
  make_manifest.py --compare DIR_A DIR_B

The manifest records the git revision, compiler, library versions, every program's
config and its hash, thread counts, the machine, and a digest of each program's results
without its timing columns: two runs with the same digests computed the same numbers.
Standard library only, so any python3 runs it.
"""
import argparse
import datetime
import hashlib
import json
import os
import platform
import subprocess
import sys

LIBRARIES = [
    "libopenvdb-dev", "libembree-dev", "libcgal-dev", "libeigen3-dev", "libtbb-dev",
    "libopenmesh-dev", "libpugixml-dev", "nlohmann-json3-dev", "libyaml-cpp-dev",
    "libcli11-dev", "libgtest-dev", "libbenchmark-dev", "python3-matplotlib", "python3-numpy",
]


def run(cmd, cwd=None):
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True,
                              check=False).stdout.strip()
    except OSError:
        return ""


def sha256_bytes(data):
    return hashlib.sha256(data).hexdigest()


def sha256_file(path):
    with open(path, "rb") as f:
        return sha256_bytes(f.read())


def canonical(obj):
    return json.dumps(obj, sort_keys=True, separators=(",", ":")).encode()


def deterministic_tables(results):
    """Tables with their timing columns removed."""
    out = {}
    for name, table in sorted(results.get("tables", {}).items()):
        timing = set(table.get("timing_columns", []))
        keep = [i for i, c in enumerate(table["columns"]) if c not in timing]
        out[name] = {
            "columns": [table["columns"][i] for i in keep],
            "rows": [[row[i] for i in keep] for row in table["rows"]],
        }
    return out


def results_digest(results):
    return sha256_bytes(canonical(deterministic_tables(results)))


def cmake_cache(build_dir):
    cache = {}
    path = os.path.join(build_dir, "CMakeCache.txt")
    if not os.path.exists(path):
        return cache
    with open(path) as f:
        for line in f:
            if ":" in line and "=" in line and not line.startswith(("#", "//")):
                key, value = line.rstrip("\n").split("=", 1)
                cache[key.split(":", 1)[0]] = value
    return cache


def machine():
    info = {"system": platform.system(), "kernel": platform.release(),
            "arch": platform.machine(), "cores": os.cpu_count()}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    info["cpu_model"] = line.split(":", 1)[1].strip()
                    break
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal"):
                    info["memory_gib"] = round(int(line.split()[1]) / 2**20, 1)
                    break
    except OSError:
        pass
    return info


def read_runs(results_dir):
    runs = {}
    path = os.path.join(results_dir, "runs.tsv")
    if not os.path.exists(path):
        return runs
    with open(path) as f:
        header = f.readline().rstrip("\n").split("\t")
        for line in f:
            fields = dict(zip(header, line.rstrip("\n").split("\t")))
            runs[fields["program"]] = fields
    return runs


def make_manifest(results_dir, build_dir, quick):
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    cache = cmake_cache(build_dir) if build_dir else {}
    compiler = cache.get("CMAKE_CXX_COMPILER", "c++")
    build_type = cache.get("CMAKE_BUILD_TYPE", "")
    manifest = {
        "created_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "quick": quick,
        "git": {
            "revision": run(["git", "rev-parse", "HEAD"], cwd=repo),
            "dirty": bool(run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=repo)),
            "describe": run(["git", "describe", "--always", "--dirty"], cwd=repo),
        },
        "compiler": {
            "path": compiler,
            "version": run([compiler, "--version"]).splitlines()[0:1],
            "build_type": build_type,
            "flags": cache.get("CMAKE_CXX_FLAGS", "") + " " +
                     cache.get("CMAKE_CXX_FLAGS_" + build_type.upper(), ""),
        },
        "cmake": run(["cmake", "--version"]).splitlines()[0:1],
        "libraries": {},
        "machine": machine(),
        "environment": {k: os.environ[k] for k in ("OMP_NUM_THREADS", "TBB_NUM_THREADS",
                                                    "MOTIONOPT_SHARED_DIR") if k in os.environ},
        "programs": {},
    }
    for package in LIBRARIES:
        version = run(["dpkg-query", "-W", "-f=${Version}", package])
        if version:
            manifest["libraries"][package] = version
    configs_dir = os.path.join(repo, "experiments", "configs")
    if os.path.isdir(configs_dir):
        manifest["config_files"] = {
            os.path.relpath(os.path.join(d, f), repo): sha256_file(os.path.join(d, f))
            for d, _, files in sorted(os.walk(configs_dir)) for f in sorted(files)}

    runs = read_runs(results_dir)
    names = sorted(set(runs) | {d for d in os.listdir(results_dir)
                                if os.path.exists(os.path.join(results_dir, d, "results.json"))})
    for name in names:
        entry = {}
        if name in runs:
            entry.update({"exit_code": runs[name]["exit_code"],
                          "seconds": float(runs[name]["seconds"] or 0),
                          "command": runs[name]["command"]})
        path = os.path.join(results_dir, name, "results.json")
        if os.path.exists(path):
            with open(path) as f:
                results = json.load(f)
            config = results.get("config") or {}
            entry["config"] = config
            entry["config_sha256"] = sha256_bytes(canonical(config))
            entry["threads"] = config.get("threads")
            entry["results_digest"] = results_digest(results)
            entry["peak_rss_mib"] = results.get("peak_rss_mib")
            entry["max_concurrency"] = results.get("max_concurrency")
            entry["files"] = {f: sha256_file(os.path.join(results_dir, name, f))
                              for f in sorted(os.listdir(os.path.join(results_dir, name)))
                              if f.endswith((".json", ".csv"))}
        manifest["programs"][name] = entry
    with open(os.path.join(results_dir, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=1, sort_keys=True)
        f.write("\n")
    return manifest


def compare(dir_a, dir_b):
    """Exit 0 when every program present in both folders computed the same numbers."""
    same = True
    programs = sorted(d for d in os.listdir(dir_a)
                      if os.path.exists(os.path.join(dir_a, d, "results.json")) and
                      os.path.exists(os.path.join(dir_b, d, "results.json")))
    for name in programs:
        with open(os.path.join(dir_a, name, "results.json")) as f:
            a = deterministic_tables(json.load(f))
        with open(os.path.join(dir_b, name, "results.json")) as f:
            b = deterministic_tables(json.load(f))
        if a == b:
            print(f"{name}: identical (timings aside)")
            continue
        same = False
        for table in sorted(set(a) | set(b)):
            ra, rb = a.get(table, {}).get("rows"), b.get(table, {}).get("rows")
            if ra != rb:
                first = next((i for i, (x, y) in enumerate(zip(ra or [], rb or [])) if x != y),
                             None)
                print(f"{name}/{table}: differs (first differing row {first}: "
                      f"{(ra or [None])[first or 0]} vs {(rb or [None])[first or 0]})")
    if not programs:
        print("no program results in both folders")
        return 1
    return 0 if same else 1


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", help="result folder written by run_all.sh")
    parser.add_argument("--build-dir", default="")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--compare", nargs=2, metavar=("DIR_A", "DIR_B"))
    args = parser.parse_args()
    if args.compare:
        return compare(*args.compare)
    if not args.results:
        parser.error("--results or --compare is required")
    manifest = make_manifest(args.results, args.build_dir, args.quick)
    print(f"manifest: {os.path.join(args.results, 'manifest.json')} "
          f"({len(manifest['programs'])} programs, rev {manifest['git']['describe']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
