"""Shared paths and fixtures of the Python tests. ctest passes MOTIONOPT_SHARED_DIR,
MOTIONOPT_CLI and PYTHONPATH (the build's python/ folder)."""
import os
import sys

import pytest

SHARED_DIR = os.environ.get("MOTIONOPT_SHARED_DIR", "")
PARC_DIR = os.path.join(SHARED_DIR, "parc")
CASES = ("teaser", "sfu")
HUMANOID = os.path.join(PARC_DIR, "humanoid.xml")
CLI = os.environ.get("MOTIONOPT_CLI", "")

if not os.path.isfile(HUMANOID):
    raise RuntimeError("MOTIONOPT_SHARED_DIR must name the shared folder with parc/humanoid.xml "
                       "(ctest sets it); got %r" % SHARED_DIR)


def case_dir(name):
    return os.path.join(PARC_DIR, "cases", name)


def load_weights(name):
    import yaml
    with open(os.path.join(case_dir(name), "weights.yaml")) as f:
        return yaml.safe_load(f)


@pytest.fixture(scope="session")
def humanoid():
    import motionopt
    return motionopt.Character(HUMANOID)


def import_parc():
    """PARC's own modules from the shared folder (never copied here); skips without torch."""
    try:
        import torch  # noqa: F401
    except ImportError:
        pytest.skip("torch is not installed (Debian's python3-torch): the live PARC checks need it")
    here = os.path.join(PARC_DIR, "python")
    for p in (os.path.join(here, "stubs"), here):
        if p not in sys.path:
            sys.path.insert(0, p)
    import parc.anim.kin_char_model as kcm
    import parc.motion_synthesis.motion_opt.motion_optimization as moopt
    import parc.util.file_io as file_io
    import parc.util.geom_util as geom_util
    import parc.util.motion_util as motion_util
    import parc.util.terrain_util as terrain_util
    import parc.util.torch_util as torch_util
    return dict(kcm=kcm, moopt=moopt, file_io=file_io, geom_util=geom_util,
                motion_util=motion_util, terrain_util=terrain_util, torch_util=torch_util)


def pytest_sessionfinish(session, exitstatus):
    # A file whose tests all vanished must fail, not pass as "no tests ran" (exit code 5).
    if exitstatus == 5:
        session.exitstatus = 1
