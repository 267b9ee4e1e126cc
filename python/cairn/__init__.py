"""cairn from Python: the verifier, simulator and planner behind the `cairn` command.

Every function takes a Shape and returns a result whose to_dict() is the command's --json
document and which a notebook shows as a picture (_repr_svg_, _repr_html_). Ctrl-C during a long
call ends the run as incomplete and raises Interrupted (a KeyboardInterrupt) carrying it as
.result. See README.md, "From Python".
"""

from ._cairn import __version__  # noqa: F401  (the CLI's --version)
from ._cairn import (
    AllMarkersResult,
    DesignError,
    InputError,
    Interrupted,
    PlanResult,
    ReplayResult,
    RobotVerifyResult,
    Shape,
    SimulateResult,
    SweepResult,
    ValidationResult,
    VerifyResult,
    plan,
    replay,
    simulate,
    sweep,
    validate,
    verify,
    verify_robots,
)

__all__ = [
    "AllMarkersResult",
    "DesignError",
    "InputError",
    "Interrupted",
    "PlanResult",
    "ReplayResult",
    "RobotVerifyResult",
    "Shape",
    "SimulateResult",
    "SweepResult",
    "ValidationResult",
    "VerifyResult",
    "plan",
    "replay",
    "simulate",
    "sweep",
    "validate",
    "verify",
    "verify_robots",
]
