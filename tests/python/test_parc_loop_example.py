"""experiments/scripts/parc_loop_example.py (PARC's loop over clips with motionopt as its
optimizer) runs on PARC's two shared cases for a few iterations: every clip gets a PARC ms
file that PARC's own loader reads, with the clip's frames and terrain, and a lower TOTAL."""
import os
import re
import subprocess
import sys

import numpy as np

import motionopt
from conftest import CASES, SHARED_DIR, case_dir, import_parc

SOURCE_DIR = os.environ.get("MOTIONOPT_SOURCE_DIR",
                            os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE_DIR, "experiments", "scripts", "parc_loop_example.py")


def test_parc_loop_example_runs_on_the_shared_cases(humanoid, tmp_path):
    parc = import_parc()  # skips without torch
    clips = [os.path.join(case_dir(name), "input.pkl") for name in CASES]
    env = dict(os.environ, MOTIONOPT_SHARED_DIR=SHARED_DIR)
    run = subprocess.run([sys.executable, SCRIPT, "--out-dir", str(tmp_path), "--num-iters", "3",
                          *clips], capture_output=True, text=True, env=env, timeout=240)
    assert run.returncode == 0, run.stdout + run.stderr
    reports = [line for line in run.stdout.splitlines() if line.startswith("[")]
    assert len(reports) == len(CASES), run.stdout
    assert all(line.startswith("[") for line in run.stdout.splitlines()), run.stdout  # no chatter
    for name, clip, report in zip(CASES, clips, reports):
        match = re.search(r"TOTAL (\S+) -> (\S+) in .* \(3 iterations\) -> (\S+)$", report)
        assert match, report
        before, after, out = float(match.group(1)), float(match.group(2)), match.group(3)
        assert after < before, report
        assert out == str(tmp_path / (name + "_opt.pkl"))

        source = parc["file_io"].load_ms_file(clip)
        result = parc["file_io"].load_ms_file(out)
        assert result.motion_data.root_pos.shape == source.motion_data.root_pos.shape
        assert result.motion_data.fps == source.motion_data.fps
        np.testing.assert_array_equal(result.terrain_data.hf, source.terrain_data.hf)
        assert not np.array_equal(result.motion_data.root_pos, source.motion_data.root_pos)
        # motionopt reads it back as well.
        assert motionopt.read_motion(out, humanoid).motion.num_frames == \
            source.motion_data.root_pos.shape[0]
