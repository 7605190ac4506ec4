"""The built programs, run on the tests' files (ctest names them in the environment)."""
import json
import os
import subprocess

import numpy as np


def program(variable):
    path = os.environ.get(variable)
    assert path and os.access(path, os.X_OK), f"{variable} must name the built program (ctest sets it)"
    return path


def run(variable, *args, expect=0):
    done = subprocess.run([program(variable), *map(str, args)], capture_output=True, text=True)
    assert done.returncode == expect, done.stderr
    return done


def run_json(variable, *args, expect=0):
    return json.loads(run(variable, *args, expect=expect).stdout)


def write_ppm(path, bgr):
    """A frame as a file the programs read: binary PPM is RGB."""
    h, w, _ = bgr.shape
    path.write_bytes(b"P6\n%d %d\n255\n" % (w, h) + np.ascontiguousarray(bgr[:, :, ::-1]).tobytes())
