"""Two versions of a campaign, run for run: the same trials (course, seed, configuration) in
two trials.jsonl files, before and after a change of the code.

Prints, per report row, the success of each side, the runs gained and lost with the exact
McNemar p, and the mean speed change over the runs both crossed. Rows pool boards as the
spec does.

Run: python experiments/compare_runs.py SPEC.toml BEFORE/trials.jsonl AFTER/trials.jsonl
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from roughdog.experiments.campaign import load_spec, read_results
from roughdog.experiments.report import markdown_table, paired_rows, paired_table, summarize
from roughdog.terrain.courses import pool_labels


def main(spec_path: str, before_path: str, after_path: str) -> None:
    spec = load_spec(spec_path)
    pool = pool_labels(spec.courses)
    before = {(r.terrain, r.seed, r.config): r for r in read_results(Path(before_path))}
    after = {(r.terrain, r.seed, r.config): r for r in read_results(Path(after_path))}
    keys = [k for k in after if k in before]
    results = []
    for k in keys:  # each configuration's row, its two sides as two configurations
        row = f"{pool.get(k[0], k[0])} {k[2]}"
        results.append(dataclasses.replace(before[k], terrain=row, config="before"))
        results.append(dataclasses.replace(after[k], terrain=row, config="after"))
    pool = {}
    rows = summarize(results, pool)
    print(f"{len(keys)} trials in both files\n")
    print(markdown_table(rows))
    print()
    print(paired_table(paired_rows(results, rows, pool)))
    both = [k for k in keys if before[k].success and after[k].success]
    if both:
        b = sum(before[k].speed_cm_s for k in both) / len(both)
        a = sum(after[k].speed_cm_s for k in both) / len(both)
        print(
            f"\nspeed over the {len(both)} runs both crossed: {b:.3f} -> {a:.3f} cm/s "
            f"({100 * (a / b - 1):+.1f} %)"
        )


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__.strip().splitlines()[-1])
    main(*sys.argv[1:])
