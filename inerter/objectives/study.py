"""The optimise stage's config: design variables, layouts, objectives, DoE and MOEA settings.

A design variable is ``<axle>.<network parameter>`` (``front.c_s``,
``rear.b_s``); its unit follows the networks' naming (k* spring N/m, c* damper
N s/m, b* inerter kg).  Each carries its optimisation box (Table 7-6) and its
larger DoE box (Table 7-7).  A layout is the params file's network with
(``inerter: true``) or without (``inerter: false``, the networks module's
``remove_inerters``) its inerter branch; variables whose parameter the layout
does not have are dropped from it (section 7.6.1: the conventional layout
optimises the dampers only).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from inerter.config import ConfigNode
from inerter.solver.optimiser.nsga import NsgaSettings
from inerter.solver.optimiser.pipeline import StudySettings

AXLES = ("front", "rear")
_UNIT = {"k": "N/m", "c": "N*s/m", "b": "kg"}
TARGETS = ("weighted", "spectrum")


@dataclass
class Variable:
    """One design variable: ``axle`` + network ``parameter``, boxes in SI."""

    name: str
    axle: str
    parameter: str
    unit: str
    design: tuple[float, float]
    doe: tuple[float, float]


@dataclass
class ObjectiveSettings:
    """How the objectives are computed from the ride model (section 7.4)."""

    target: str = "weighted"  # optimise J1-J3 (thesis) or S1-S3 (road spectrum)
    speed: float = 70.0  # V [m/s] of the modal weights and the road spectrum (fig. 7-5)
    q_front: float = 0.5  # q_f, eq. (7.4), (7.12)
    q_rear: float = 0.5  # q_r
    f_min: float = 0.5  # analysis band [Hz]
    f_max: float = 25.0
    points: int = 300
    road: dict = field(default_factory=lambda: {"kind": "iso8608", "class": "B"})


@dataclass
class OptimiseConfig:
    """Everything the optimise stage reads from its YAML."""

    variables: list[Variable]
    layouts: dict[str, bool]  # name -> with inerters
    objectives: ObjectiveSettings
    study: StudySettings
    retries: int = 1
    setup: str | None = None  # params file setup (default: its /car)


def _variable(name: str, node: ConfigNode) -> Variable:
    if "." not in name or name.split(".", 1)[0] not in AXLES:
        raise node.error(
            name, "bad design variable name", expected="<front|rear>.<network parameter>, e.g. front.c_s"
        )
    axle, par = name.split(".", 1)
    unit = _UNIT.get(par[:1])
    if unit is None:
        raise node.error(
            name,
            f"parameter {par!r} is not a spring, damper or inerter",
            expected="a name starting with k, c or b",
        )
    sub = node.sub(name)
    design = sub.quantities("design", unit, length=2, min=0)
    doe = sub.quantities("doe", unit, design, length=2, min=0)
    sub.done()
    for box, what in ((design, "design"), (doe, "doe")):
        if not box[0] < box[1]:
            raise sub.error(
                what,
                f"lower bound {box[0]:g} not below upper bound {box[1]:g}",
                expected="[lower, upper] with lower < upper",
            )
    if doe[0] > design[0] or doe[1] < design[1]:
        raise sub.error(
            "doe",
            "the DoE box must contain the design box (Table 7-7 vs 7-6)",
            expected=f"lower <= {design[0]:g} and upper >= {design[1]:g} {unit}",
        )
    return Variable(name, axle, par, unit, (design[0], design[1]), (doe[0], doe[1]))


def load_optimise_config(node: ConfigNode) -> OptimiseConfig:
    """Validate an optimise config (see configs/optimise/thesis.yaml for every key)."""
    seed = node.integer("seed", 1, min=0)
    setup = node.string("setup", None)
    dv = node.sub("design")
    variables = [_variable(k, dv) for k in dv.keys()]
    dv.done()
    if not variables:
        raise node.error("design", "no design variables", expected="at least one <axle>.<parameter>")

    lay = node.sub("layouts", {"conventional": {"inerter": False}, "inerter": {"inerter": True}})
    layouts = {}
    for name in lay.keys():
        sub = lay.sub(name)
        layouts[name] = sub.boolean("inerter")
        sub.done()
    lay.done()
    if not layouts:
        raise node.error("layouts", "no layouts", expected="conventional and/or inerter")

    ob = node.sub("objectives", {})
    fr = ob.sub("frequency", {})
    road = ob.raw("road", {"kind": "iso8608", "class": "B"})
    if not isinstance(road, dict):
        raise ob.error("road", f"got {road!r}", expected="a mapping (kind: iso8608 | power_law)")
    obj = ObjectiveSettings(
        target=ob.string("target", "weighted", choices=TARGETS),
        speed=ob.quantity("speed", "m/s", 70.0, min=0, strict_min=True),
        q_front=ob.quantity("q_front", "1", 0.5, min=0, max=1),
        q_rear=ob.quantity("q_rear", "1", 0.5, min=0, max=1),
        f_min=fr.quantity("min", "Hz", 0.5, min=0, strict_min=True),
        f_max=fr.quantity("max", "Hz", 25.0, min=0, strict_min=True),
        points=fr.integer("points", 300, min=20, max=20000),
        road=road,
    )
    fr.done()
    ob.done()
    if obj.f_max <= obj.f_min:
        raise fr.error("max", f"{obj.f_max:g} Hz not above min {obj.f_min:g} Hz", expected="max > min")
    if obj.q_front + obj.q_rear <= 0:
        raise ob.error("q_front", "q_front and q_rear are both zero", expected="at least one > 0")
    from inerter.objectives.road import make_road

    make_road(ConfigNode(dict(road), ob.file, ob.key("road")))  # validate now, not in a worker

    doe = node.sub("doe", {})
    pts = doe.raw("points", [80, 80, 120])
    if (
        not isinstance(pts, list)
        or len(pts) != 3
        or not all(isinstance(p, int) and not isinstance(p, bool) and p >= 5 for p in pts)
    ):
        raise doe.error(
            "points", f"got {pts!r}", expected="three integers >= 5 (J1, J2, J3), e.g. [80, 80, 120]"
        )
    ns = node.sub("nsga", {})
    sq = node.sub("sqp", {})
    study = StudySettings(
        doe_points=list(pts),
        validation_points=doe.integer("validation", 50, min=1),
        validation_space=doe.string("validation_space", "doe", choices=["doe", "design"]),
        kriging_starts=doe.integer("kriging_starts", 5, min=1, max=50),
        chunk=doe.integer("chunk", 8, min=1, max=1000),
        nsga=NsgaSettings(
            pop_size=ns.integer("population", 100, min=4),
            generations=ns.integer("generations", 100, min=1),
            crossover_prob=ns.quantity("crossover", "1", 0.8, min=0, max=1),
            crossover_eta=ns.quantity("crossover_eta", "1", 15.0, min=0),
            mutation_eta=ns.quantity("mutation_eta", "1", 20.0, min=0),
            seed=seed,
        ),
        sqp=sq.boolean("enabled", True),
        sqp_maxiter=sq.integer("maxiter", 50, min=1),
        seed=seed,
    )
    for sub in (doe, ns, sq):
        sub.done()
    rn = node.sub("runner", {})
    retries = rn.integer("retries", 1, min=0, max=10)
    rn.done()
    node.done()
    return OptimiseConfig(variables, layouts, obj, study, retries, setup)
