#!/usr/bin/env python3
"""experiments/scripts/slurm_batch.sbatch on a real (one-node) Slurm cluster.

Run inside tests/slurm/slurm_cluster.sh (SLURM_CONF and MOTIONOPT_SLURM_DIR set):
  slurm_batch_test.py --motionopt BUILD/experiments/cli/motionopt --source SRC --shared SHARED

A manifest of 12 clips (PARC's two cases, nine clips of the bundled example, one corrupt),
an array of 4 tasks:
  1. sbatch --wait: every good clip optimized exactly once, the corrupt one failed with its
     error in batch_summary.json; every task's state in scontrol and in the completion log
     matches what the summary says of its slice;
  2. the same array again: nothing redone;
  3. a fresh array, one task scancel'ed in the middle of a clip: nothing partial or corrupt
     left; resubmitted, the array optimizes exactly the clips that were missing.
Waits are bounded; nothing asserts how long anything takes.
"""
import argparse
import json
import os
import pickle
import re
import subprocess
import sys
import time
from pathlib import Path

TASKS = 4
CORRUPT = "truncated_walk.pkl"


def fail(message):
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def run(args, **kwargs):
    return subprocess.run(args, capture_output=True, text=True, **kwargs)


def wait_for(predicate, seconds, what):
    end = time.monotonic() + seconds
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > end:
            fail("timed out after %d s waiting for %s" % (seconds, what))
        time.sleep(0.1)


def shard_range(index, count, clips):
    # MimicKit's split, as motionopt's manifest.h: Python's round() (half to even).
    return round(index * clips / count), round((index + 1) * clips / count)


def make_inputs(work, motionopt, shared):
    clips = []
    for seed in (1, 2, 3):
        folder = work / ("example%d" % seed)
        out = run([motionopt, "example", "--out-dir", str(folder), "--seed", str(seed)])
        check(out.returncode == 0, "motionopt example: " + out.stderr)
        clips.append(sorted(str(p) for p in (folder / "clips").glob("*.pkl")))
    # The example's character has PARC's body tree, so PARC's humanoid takes every clip.
    config = (work / "example1" / "example.yaml").read_text()
    config = re.sub(r"(?m)^char_model:.*$", "char_model: %s/parc/humanoid.xml" % shared, config)
    (work / "batch.yaml").write_text(config)
    corrupt = work / CORRUPT
    corrupt.write_bytes(Path(clips[0][0]).read_bytes()[:4000])
    teaser = "%s/parc/cases/teaser/input.pkl" % shared
    sfu = "%s/parc/cases/sfu/input.pkl" % shared
    manifest = clips[0] + [teaser, str(corrupt)] + clips[1] + [sfu] + clips[2]
    check(len(manifest) == 12, "expected 12 clips, have %d" % len(manifest))
    with open(work / "manifest.yaml", "w") as f:
        f.write("motions:\n")
        for clip in manifest:
            f.write("  - {file: %s, weight: 1.0}\n" % clip)
    return work / "manifest.yaml", work / "batch.yaml", manifest


class Array:
    """One submission of slurm_batch.sbatch over the manifest."""

    def __init__(self, args, work, manifest, config, out, label, iters):
        self.label = label
        self.logs = work / "logs"
        self.logs.mkdir(exist_ok=True)
        env = dict(os.environ, MOTIONOPT=args.motionopt,
                   EXTRA_ARGS="--set num_iters=%d" % iters)
        self.command = [
            "sbatch", "--parsable", "--array=0-%d" % (TASKS - 1), "--cpus-per-task=1",
            "--mem=1G", "--job-name=motionopt-" + label, "--chdir", str(work),
            "--output", str(self.logs / (label + "-%A_%a.log")),
            str(Path(args.source) / "experiments/scripts/slurm_batch.sbatch"),
            str(manifest), str(config), str(out)]
        self.env = env
        self.job = None

    def submit(self, wait):
        command = self.command[:1] + (["--wait"] if wait else []) + self.command[1:]
        result = run(command, env=self.env, timeout=600 if wait else 60)
        match = re.match(r"^(\d+)", result.stdout.strip())
        check(match is not None, "sbatch %s: %s %s" % (self.label, result.stdout, result.stderr))
        self.job = match.group(1)
        return result.returncode

    def task_log(self, task):
        return (self.logs / ("%s-%s_%d.log" % (self.label, self.job, task))).read_text()

    def clip_lines(self):
        """{clip path: [status, ...]} from every task's "[k/n] FILE: STATUS" lines."""
        seen = {}
        for task in range(TASKS):
            for m in re.finditer(r"(?m)^\[\d+/\d+\] (.*): (optimized|skipped|failed)",
                                 self.task_log(task)):
                seen.setdefault(m.group(1), []).append(m.group(2))
        return seen

    def states(self):
        """{task: (JobState, ExitCode)} from scontrol, one line per array task."""
        out = run(["scontrol", "--oneliner", "show", "job", self.job])
        check(out.returncode == 0, "scontrol show job %s: %s" % (self.job, out.stderr))
        states = {}
        for line in out.stdout.splitlines():
            fields = dict(f.split("=", 1) for f in line.split() if "=" in f)
            if fields.get("ArrayJobId") == self.job and fields.get("ArrayTaskId", "").isdigit():
                states[int(fields["ArrayTaskId"])] = (fields["JobState"], fields["ExitCode"])
        return states

    def completion_log(self):
        """{task: (JobState, ExitCode)} from the jobcomp/filetxt log."""
        states = {}
        path = Path(os.environ["MOTIONOPT_SLURM_DIR"]) / "jobcomp.log"
        for line in path.read_text().splitlines() if path.exists() else []:
            fields = dict(f.split("=", 1) for f in line.split() if "=" in f)
            if fields.get("ArrayJobId") == self.job:
                states[int(fields["ArrayTaskId"])] = (fields["JobState"], fields["ExitCode"])
        return states

    def finished(self):
        out = run(["squeue", "--noheader", "--jobs", self.job])
        return out.returncode == 0 and out.stdout.strip() == ""


def expected_states(summary):
    """What each task's state must be: FAILED (exit 1) when a clip of its slice failed."""
    n = summary["num_clips"]
    failed = {c["index"] for c in summary["clips"] if c["status"] == "failed"}
    expected = {}
    for task in range(TASKS):
        begin, end = shard_range(task, TASKS, n)
        bad = any(begin <= i < end for i in failed)
        expected[task] = ("FAILED", "1:0") if bad else ("COMPLETED", "0:0")
    return expected


def load_summary(out):
    return json.loads((out / "batch_summary.json").read_text())


def check_whole(out):
    """Every file in the output folder is whole: outputs unpickle, JSON parses, no temps."""
    for path in out.iterdir():
        name = path.name
        check(".tmp-" not in name, "temporary file left: %s" % path)
        if name.endswith("_opt.pkl"):
            with open(path, "rb") as f:
                outer = pickle.load(f)
            pickle.loads(outer["motion_data"])  # needs numpy: Debian's /usr/bin/python3
        elif name.endswith(".json"):
            json.loads(path.read_text())


def clip_statuses(out):
    """{clip path: status} from batch_summary.json."""
    return {clip["input"]: clip["status"] for clip in load_summary(out)["clips"]}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--motionopt", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--shared", required=True)
    args = parser.parse_args()
    if "SLURM_CONF" not in os.environ or "MOTIONOPT_SLURM_DIR" not in os.environ:
        fail("run me inside tests/slurm/slurm_cluster.sh")
    work = Path(os.environ["MOTIONOPT_SLURM_DIR"]) / "test"
    work.mkdir()
    manifest, config, clips = make_inputs(work, args.motionopt, args.shared)
    corrupt = str(work / CORRUPT)
    good = [c for c in clips if c != corrupt]

    # 1. The whole array, waited for.
    out = work / "out"
    first = Array(args, work, manifest, config, out, "first", iters=20)
    rc = first.submit(wait=True)
    check(rc == 1, "sbatch --wait: exit %d, expected 1 (the corrupt clip's task)" % rc)
    seen = first.clip_lines()
    for clip in clips:
        want = ["failed"] if clip == corrupt else ["optimized"]
        check(seen.get(clip) == want, "%s: %s in the task logs, expected %s"
              % (clip, seen.get(clip), want))
    summary = load_summary(out)
    check(summary["num_clips"] == 12 and summary["done"] == 11 and summary["failed"] == 1,
          "summary counts: %s" % {k: summary[k] for k in ("num_clips", "done", "failed")})
    for clip in summary["clips"]:
        if clip["input"] == corrupt:
            check(clip["status"] == "failed" and CORRUPT in clip.get("error", ""),
                  "corrupt clip in the summary: %s" % clip)
        else:
            check(clip["status"] == "done" and clip["after"]["TOTAL"] < clip["before"]["TOTAL"],
                  "clip in the summary: %s" % clip)
    expected = expected_states(summary)
    states = first.states()
    check(states == expected, "scontrol states %s, the summary says %s" % (states, expected))
    completion = wait_for(lambda: len(first.completion_log()) == TASKS and first.completion_log(),
                          30, "the completion log")
    check(completion == expected,
          "completion log states %s, the summary says %s" % (completion, expected))
    check_whole(out)
    print("slurm: array %s: 11 clips optimized once, %s failed; states %s"
          % (first.job, CORRUPT, states))

    # 2. The same array again: every good clip skipped, outputs untouched.
    stamps = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in out.glob("*_opt.pkl")}
    again = Array(args, work, manifest, config, out, "again", iters=20)
    rc = again.submit(wait=True)
    check(rc == 1, "resubmission: exit %d, expected 1" % rc)
    seen = again.clip_lines()
    for name in good:
        check(seen.get(name) == ["skipped"], "%s on resubmission: %s" % (name, seen.get(name)))
    check(seen.get(corrupt) == ["failed"], "corrupt clip on resubmission: %s" % seen.get(corrupt))
    check(stamps == {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in out.glob("*_opt.pkl")},
          "outputs rewritten by the resubmission")
    check(again.states() == expected, "resubmission states %s" % again.states())
    print("slurm: array %s: nothing redone" % again.job)

    # 3. A fresh array; the last task cancelled while its first clip runs. Clips long enough
    # (about 3 s at 1 thread, unloaded) that the cancel lands while the clip still runs.
    out = work / "out_cancelled"
    cancelled_task = TASKS - 1
    begin, end = shard_range(cancelled_task, TASKS, len(clips))
    victim = Path(clips[begin]).stem + "_opt"
    fresh = Array(args, work, manifest, config, out, "fresh", iters=600)
    fresh.submit(wait=False)
    wait_for(lambda: (out / (victim + ".log")).exists(), 300, "clip %s to start" % victim)
    check(not (out / (victim + ".pkl")).exists(), "%s finished before the cancel" % victim)
    cancel = run(["scancel", "%s_%d" % (fresh.job, cancelled_task)])
    check(cancel.returncode == 0, "scancel: " + cancel.stderr)
    wait_for(fresh.finished, 300, "array %s to finish" % fresh.job)
    states = fresh.states()
    check(states[cancelled_task][0] == "CANCELLED", "cancelled task's state: %s" % states)
    check(not (out / (victim + ".pkl")).exists() and not (out / (victim + ".summary.json")).exists(),
          "the cancelled clip %s left output" % victim)
    check_whole(out)
    # The cancelled task never wrote batch_summary.json, the others did (over every clip).
    statuses = clip_statuses(out)
    missing = sorted(c for c in good if statuses.get(c) != "done")
    check(clips[begin] in missing, "the cancelled clip is not missing: %s" % missing)
    check(all(statuses.get(c) == "done" for c in clips[:begin] if c != corrupt),
          "clips of the other tasks not done: %s" % statuses)

    resubmitted = Array(args, work, manifest, config, out, "resubmitted", iters=600)
    rc = resubmitted.submit(wait=True)
    check(rc == 1, "resubmitted array: exit %d, expected 1" % rc)
    seen = resubmitted.clip_lines()
    optimized = sorted(clip for clip, s in seen.items() if s == ["optimized"])
    check(optimized == missing, "resubmission optimized %s, missing were %s" % (optimized, missing))
    for clip in good:
        check(seen.get(clip) in (["optimized"], ["skipped"]), "%s: %s" % (clip, seen.get(clip)))
    summary = load_summary(out)
    check(summary["done"] == 11 and summary["failed"] == 1, "final summary: %s" % summary)
    check(resubmitted.states() == expected_states(summary), "states %s" % resubmitted.states())
    check_whole(out)
    print("slurm: array %s: task %d cancelled in %s; array %s optimized exactly the %d missing"
          " clips %s" % (fresh.job, cancelled_task, victim, resubmitted.job, len(missing), missing))


if __name__ == "__main__":
    main()
