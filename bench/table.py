#!/usr/bin/python3
"""Markdown table of the medians in a bench_step Google Benchmark JSON file.

  bench/table.py bench/results/cpp-2core-avx512.json [--filter Step/]
"""
import argparse
import json

COLUMNS = [  # (counter, header, format)
    ("items_per_second", "agent-steps/s", "%.1f"),
    ("rtf", "RTF", "%.2f"),
    ("idle_items/s", "idle agent-steps/s", "%.1f"),
    ("idle_rtf", "idle RTF", "%.2f"),
    ("render%", "render %", "%.1f"),
    ("perception%", "perc. %", "%.1f"),
    ("policy%", "policy %", "%.2f"),
    ("dynamics%", "dyn. %", "%.1f"),
    ("expert%", "expert %", "%.1f"),
    ("bookkeeping%", "book. %", "%.1f"),
    ("render_us", "render us", "%.0f"),
    ("render_cpu_us", "render cpu us", "%.0f"),
    ("dynamics_us", "dyn. us", "%.0f"),
    ("dynamics_cpu_us", "dyn. cpu us", "%.0f"),
    ("Mrays/s", "Mrays/s", "%.1f"),
    ("GMAC/s", "GMAC/s", "%.2f"),
    ("policy_GMAC/s", "policy GMAC/s", "%.2f"),
]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file")
    p.add_argument("--filter", default="")
    a = p.parse_args()
    doc = json.load(open(a.file))
    benches = [b for b in doc["benchmarks"] if a.filter in b["name"]]
    aggregated = any(b.get("run_type") == "aggregate" for b in benches)
    rows = [b for b in benches if not aggregated or b.get("aggregate_name") == "median"]
    used = [c for c in COLUMNS if any(c[0] in b for b in rows)]
    print("| benchmark | " + " | ".join(h for _, h, _ in used) + " |")
    print("| --- |" + " ---: |" * len(used))
    for b in rows:
        name = b.get("run_name", b["name"])
        cells = [(f % b[c]) if c in b else "" for c, _, f in used]
        print("| " + name + " | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
