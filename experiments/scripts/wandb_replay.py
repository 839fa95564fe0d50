#!/usr/bin/env python3
"""Replay a motionopt optimization log (one JSON object per line, as written by
OptimizationLogger / motion_contact_optimization's log_file) into Weights & Biases.

    python3 experiments/scripts/wandb_replay.py run.jsonl [--project "motion optimization"]
                                                [--name EXP] [--dry-run]

Each line becomes one wandb.log call with step = its "Iteration" (PARC's step key). The run is
named by --name, else by the lines' "exp_name". Without the wandb package the script says so
in one line and exits 0 (nothing else to do); --dry-run prints what would be sent.
"""
import argparse
import json
import sys


def read_log(path):
    records = []
    with open(path, "r", encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError as e:
                sys.exit(f"{path}:{number}: not a JSON object ({e.msg})")
    return records


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("log_file")
    parser.add_argument("--project", default="motion optimization")  # PARC's project name
    parser.add_argument("--name", default=None)
    parser.add_argument("--dry-run", action="store_true")
    args = parser.parse_args()

    records = read_log(args.log_file)
    name = args.name or next((r["exp_name"] for r in records if "exp_name" in r), None)
    if args.dry_run:
        for r in records:
            print({k: v for k, v in r.items() if k != "exp_name"})
        return 0
    try:
        import wandb
    except ImportError:
        print("wandb_replay: the wandb package is not installed; nothing sent "
              f"({len(records)} records in {args.log_file})")
        return 0
    run = wandb.init(project=args.project, name=name)
    for r in records:
        step = int(r.get("Iteration", 0))
        wandb.log({k: v for k, v in r.items() if k != "exp_name"}, step=step)
    run.finish()
    print(f"wandb_replay: sent {len(records)} records to {args.project}/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
