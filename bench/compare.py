#!/usr/bin/python3
"""Diff two benchmark outputs: the median of a metric per benchmark, new / base.

Reads Google Benchmark JSON (--benchmark_out=FILE --benchmark_out_format=json) or the JSON
lines of `swarmsim bench` (one object per run). Example:
  bench/compare.py bench/results/cpp-2core-avx512.json /tmp/new.json
  bench/compare.py --metric rtf --fail-below 0.9 base.json new.json
"""
import argparse
import json
import statistics
import sys

# Google Benchmark counter -> the same figure in `swarmsim bench` lines.
JSONL_NAMES = {"items_per_second": "agent_steps_per_s", "rtf": "real_time_factor"}


def load(path, metric):
    """{benchmark name: median of metric} of one file."""
    text = open(path).read()
    try:
        doc = json.loads(text)
    except json.JSONDecodeError:
        doc = None
    runs = {}
    if isinstance(doc, dict) and "benchmarks" in doc:
        medians = {}
        for b in doc["benchmarks"]:
            if metric not in b:
                continue
            name = b.get("run_name", b["name"])
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    medians[name] = b[metric]
            else:
                runs.setdefault(name, []).append(b[metric])
        out = {k: statistics.median(v) for k, v in runs.items()}
        out.update(medians)
        return out
    key = JSONL_NAMES.get(metric, metric)
    for line in text.splitlines():
        if not line.strip():
            continue
        j = json.loads(line)
        if key not in j:
            continue
        name = "{policy}{lab}/n:{agents}/E:{episodes}/T:{threads}/{g[0]}x{g[1]}+{d[0]}".format(
            lab="+labels" if j.get("expert_labels") else "", g=j["gray"], d=j["depth"], **j)
        runs.setdefault(name, []).append(j[key])
    return {k: statistics.median(v) for k, v in runs.items()}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("base")
    p.add_argument("new")
    p.add_argument("--metric", default="items_per_second",
                   help="counter to compare, higher is better (default items_per_second = agent-steps/s)")
    p.add_argument("--filter", default="", help="only benchmarks whose name contains this")
    p.add_argument("--fail-below", type=float, default=None,
                   help="exit 1 when any new/base ratio is below this (e.g. 0.9)")
    a = p.parse_args()
    base, new = load(a.base, a.metric), load(a.new, a.metric)
    names = [n for n in base if n in new and a.filter in n]
    if not names:
        print("no benchmark with metric %r in both files" % a.metric, file=sys.stderr)
        return 2
    width = max(len(n) for n in names)
    print("%-*s %14s %14s %8s" % (width, "benchmark", "base", "new", "new/base"))
    worst = float("inf")
    for n in names:
        ratio = new[n] / base[n] if base[n] else float("nan")
        worst = min(worst, ratio)
        print("%-*s %14.4g %14.4g %8.3f" % (width, n, base[n], new[n], ratio))
    for n in sorted(set(base) ^ set(new)):
        if a.filter in n:
            print("%-*s only in %s" % (width, n, a.base if n in base else a.new))
    if a.fail_below is not None and worst < a.fail_below:
        print("slower than %.2f x the base" % a.fail_below, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
