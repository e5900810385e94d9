"""Input helpers shared by tools/render.py (plane scenarios) and tools/render_arm.py
(Nao arm scenarios): one exception for bad input (exit status 2) and the readers
both scripts validate their files with. Standard library only."""

import json
import math


class InputProblem(Exception):
    """Bad input: exit status 2."""


def read_json(path, what):
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise InputProblem("%s file '%s': cannot be read (%s)" % (what, path, e.strerror or e))
    except (ValueError, UnicodeDecodeError) as e:
        raise InputProblem("%s file '%s': malformed JSON (%s)" % (what, path, e))


def is_number(v):
    return not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(float(v))
