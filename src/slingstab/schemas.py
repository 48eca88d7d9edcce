"""The ``--json`` documents as plain dataclasses, and their JSON Schemas.

Every ``--json`` output is built as one of these dataclasses and serialized by
:func:`dump`, and ``slingstab schema NAME`` prints the JSON Schema that
pydantic generates from the same dataclasses (:func:`json_schema`), so the
schema and the output cannot drift apart.  pydantic is imported only there:
building and printing a document needs nothing beyond the standard library.
Every document carries ``schema_version`` (bumped on any incompatible change)
and the ``slingstab_version`` that wrote it.

A field's description is ``dataclasses.field(metadata={"description": ...})``
(see :func:`described`), which pydantic reads as ``Field(description=...)``;
:data:`CONFIG` is given to pydantic as each class's ``__pydantic_config__``.

Units: nondimensional quantities use the paper's units (time v/g, length
v²/g); dimensional ones carry the unit in their name (``_ft``, ``_m``,
``_kg``, ``_s``) or in the document's ``time_unit``.
"""
from __future__ import annotations

import dataclasses
import json
import math
from typing import Union, Literal, Optional

from . import __version__

SCHEMA_VERSION = 1

Verdict = Literal["stable", "static", "dynamic", "static+dynamic", "marginal"]
Kind = Literal["static", "dynamic"]
SubsystemName = Literal["longitudinal", "lateral"]
TimeUnit = Literal["s", "v/g"]

#: What each state variable is (the README's table, the --help texts and the JSON Schema say the same).
STATE_MEANINGS = {
    "u": "u, speed perturbation Δv/v",
    "gamma": "γ, flight-path angle",
    "q": "q = dδ/dt, rate of the tether angle δ (not a pitch rate)",
    "delta": "δ, tether polar angle from its trim θe (in the plane of flight)",
    "phi": "φ, flight-path heading (not a bank angle)",
    "r": "r = dε/dt, rate of the tether angle ε (not a yaw rate)",
    "epsilon": "ε, tether azimuth (swing out of the plane of flight)",
    "gamma_T": "γ_T, pitch of the thrust axes (thrust lag)",
    "psi_T": "ψ_T, heading of the thrust axes (thrust lag)",
}
STATES_HELP = "States: " + "; ".join(STATE_MEANINGS.values()) + ". Helicopter and load are point masses (no attitude)."

#: pydantic configuration of every document class (no extra keys; in serialization mode every key is required).
CONFIG = {"extra": "forbid", "json_schema_serialization_defaults_required": True}


def num(x) -> Optional[float]:
    """A finite float or None (JSON has no inf or NaN)."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def described(text: str, default=dataclasses.MISSING):
    """A dataclass field with a description for the schema (pydantic reads ``metadata`` as Field kwargs)."""
    return dataclasses.field(default=default, metadata={"description": text})


def record(cls=None, *, describe: bool = True):
    """Make ``cls`` a keyword-only dataclass with the documents' pydantic configuration.

    The class's own docstring (None if it has none) is kept as ``_schema_description``, the only
    description the schema gives the object (:mod:`dataclasses` puts a generated signature into an
    empty ``__doc__``).  ``@record(describe=False)`` keeps the docstring out of the schema.
    """
    if cls is None:
        return lambda c: record(c, describe=describe)
    cls.__pydantic_config__ = CONFIG
    cls._schema_description = cls.__doc__ if describe else None
    return dataclasses.dataclass(kw_only=True)(cls)


@record
class Document:
    """Fields every ``--json`` document starts with."""

    schema_version: Literal[1] = described("Version of this document's layout.", default=SCHEMA_VERSION)
    slingstab_version: str = described("The slingstab that wrote it.", default=__version__)

    def dump(self) -> str:
        """The document as indented JSON text (never NaN or Infinity: they are not JSON)."""
        return dump(self)


def dump(doc) -> str:
    """``doc`` (a document dataclass) as indented JSON text, keys in field order.

    Undefined numbers (NaN, ±inf) become null; numpy scalars become the Python numbers they hold.
    """
    return json.dumps(to_dict(doc), indent=2, ensure_ascii=False, allow_nan=False)


def to_dict(doc) -> dict:
    """``doc`` as the plain dict that :func:`dump` writes as JSON (NaN and ±inf as None)."""
    return _plain(dataclasses.asdict(doc))


def _plain(x):
    """JSON-ready values at any depth: NaN and ±inf become None, numpy scalars Python ones."""
    if isinstance(x, float):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (str, bool, int)) or x is None:
        return x
    if hasattr(x, "item"):  # a numpy scalar (np.bool_, np.int64, ...), without importing numpy
        return _plain(x.item())
    raise TypeError(f"{type(x).__name__} is not JSON-serializable")


ThrustLag = Union[float, Literal["inf"]]
THRUST_LAG_HELP = "τ̂ = τ g/v, lag of the thrust axes behind the flight path [-]: 0 = the paper, \"inf\" = inertial axes"


@record
class Complex:
    """A complex number; eigenvalues are always given this way."""

    real: float
    imag: float

    @classmethod
    def of(cls, z, scale: float = 1.0) -> "Complex":
        """``z / scale`` as a :class:`Complex`.

        Parameters
        ----------
        z : complex
            Any number with ``.real`` and ``.imag`` (a Python or numpy complex, or a float).
        scale : float
            Divisor of both parts (e.g. a time scale, to give a rate in another unit of time).
        """
        return cls(real=float(z.real) / scale, imag=float(z.imag) / scale)


@record
class Parameters:
    """The four nondimensional numbers of the point."""

    mass_ratio: float = described("m̂ = m/M")
    length: Optional[float] = described("ℓ̂ = ℓ g/v² (null when not given)")
    drag_weight: float = described("load D/W = tan θe")
    ballistic_ratio: float = described("b = (K_H/M)/(K_L/m)")
    theta_e_deg: float = described("trail angle θe [deg]")


@record
class Inputs:
    """The dimensional inputs, echoed in SI units (null when not given)."""

    helicopter_mass_kg: float
    load_mass_kg: float
    speed_m_s: float
    speed_kt: float
    tether_length_m: Optional[float]
    tether_length_ft: Optional[float]
    load_drag_area_m2: Optional[float]
    helicopter_drag_area_m2: Optional[float]
    drag_weight_quoted: Optional[float] = described("D/W as quoted (e.g. the paper's 1.54 for the CH-54)")
    drag_weight_from_area: Optional[float] = described("D/W from the load drag area at this density")
    air_density_kg_m3: float
    gravity_m_s2: float
    v_over_g_s: float = described("the paper's unit of time v/g [s]")
    v2_over_g_m: float = described("the paper's unit of length v²/g [m]")


# -- modes ------------------------------------------------------------------
@record
class Eigenvalue(Complex):
    """One eigenvalue [1/time_unit] with its damp()-style data and mode shape."""

    mode: str
    structural: bool = described("the exact zero of a rigid mode, never an instability")
    damping_ratio: Optional[float]
    natural_frequency: float = described("|λ| [rad/time_unit]")
    period: Optional[float] = described("2π/|Im λ| [time_unit]")
    time_to_double: Optional[float]
    time_to_half: Optional[float]
    shape: dict[str, Complex] = described("eigenvector, largest component 1; q, r per time_unit. " + STATES_HELP)


# The published schema gives this object no description: describe=False keeps the docstring out.
@record(describe=False)
class SubsystemModes:
    """The JSON form of one subsystem's modes (:meth:`slingstab.stability.SubsystemModes.to_record`).

    Like :class:`Eigenvalue` (:meth:`slingstab.stability.Mode.to_record`), it declares what each
    field means; eigenvalues and the matrix are in the document's ``time_unit``.
    """

    states: list[str] = described("the state vector: " + "; ".join(f"{k}: {v}" for k, v in STATE_MEANINGS.items()))
    eigenvalues: list[Eigenvalue]
    stable: bool
    instability: list[Kind]
    verdict: Verdict
    matrix: Optional[list[list[float]]] = described("the state matrix A (x' = A x, rates and time in time_unit); with --matrices only", default=None)


@record
class ModesDocument(Document):
    """``slingstab modes --json``."""

    parameters: Parameters
    time_unit: TimeUnit = described("unit of time of every eigenvalue, frequency and period")
    v_over_g_s: Optional[float] = described("v/g [s] with dimensional inputs")
    inputs: Optional[Inputs] = described("dimensional inputs when given")
    thrust_lag: ThrustLag = described(THRUST_LAG_HELP, default=0.0)
    longitudinal: SubsystemModes
    lateral: SubsystemModes
    stable: bool
    instability: list[Kind]
    verdict: Verdict
    assumptions: list[str] = described("the modelling assumptions these numbers rest on")


# -- critical-length --------------------------------------------------------
CRITICAL_LENGTH_HELP = ("longest ℓ̂c such that every shorter tether is stable (static or dynamic loss alike) [v²/g]; "
                        "0 when even the shortest tether (length_min) is unstable; null when stable up to length_limit")
StabilityLoss = Literal["static", "dynamic", "static+dynamic", "marginal"]


@record
class LengthLoss:
    """A boundary along ℓ̂: where stability is lost (or regained) and the kind of instability beyond (or below) it."""

    length: float = described("ℓ̂ [v²/g]")
    kind: StabilityLoss = described("static: a real eigenvalue crosses 0; dynamic: a complex pair crosses the imaginary axis")


@record
class CriticalLengthBranch:
    """One subsystem along ℓ̂: its critical length, stable intervals and closed-form static boundary."""

    critical_length: Optional[float] = described(CRITICAL_LENGTH_HELP)
    critical_length_ft: Optional[float] = None
    critical_length_m: Optional[float] = None
    equation: str = described("how the stable intervals were found")
    stable_intervals: list[list[Optional[float]]] = described("every stable ℓ̂ interval [v²/g] from length_min (null end: unbounded, or up to length_limit)")
    losses: list[LengthLoss] = described("each ℓ̂ where stability is lost with increasing ℓ̂, and how")
    gains: list[LengthLoss] = described("each ℓ̂ where stability is regained, and the kind of instability below it")
    shortest: Verdict = described("verdict on the shortest tether, ℓ̂ = length_min")
    static_boundary: Optional[float] = described("closed-form static boundary (the constant term's root) [v²/g]: a real eigenvalue crosses 0 there; it is the critical length only when nothing is lost before it; null: none")
    static_boundary_ft: Optional[float] = None
    static_boundary_m: Optional[float] = None
    static_equation: str = described("where the static boundary comes from")


@record
class CriticalLengthDocument(Document):
    """``slingstab critical-length --json``.

    The flat ``critical_length*`` keys are always the *governing* answer: the
    longest ℓ̂c such that every shorter tether is stable, for the vehicle as a
    whole (0 when there is no safe length, see ``answer``); the two
    subsystems' own values and closed-form static boundaries are in
    ``longitudinal`` and ``lateral``.
    """

    mass_ratio: float
    drag_weight: float
    theta_e_deg: float
    ballistic_ratio: float
    critical_length: Optional[float] = described("governing " + CRITICAL_LENGTH_HELP)
    critical_length_ft: Optional[float] = described("governing ℓc [ft] (dimensional inputs; 0 with critical_length 0)")
    critical_length_m: Optional[float] = described("governing ℓc [m] (dimensional inputs; 0 with critical_length 0)")
    answer: Literal["critical length", "no loss up to the searched limit", "unstable on the shortest tethers",
                    "no stable tether length"] = described("what critical_length says")
    answer_text: str = described("the answer in words")
    governing: SubsystemName = described("the subsystem whose critical length is the shorter (lateral on a tie)")
    loss: Optional[StabilityLoss] = described("how stability is lost at the governing critical length (null: not lost there)")
    stable_intervals: list[list[Optional[float]]] = described("the ℓ̂ intervals where the whole vehicle is stable [v²/g]")
    thrust_lag: ThrustLag = described(THRUST_LAG_HELP, default=0.0)
    length_min: float = described("shortest ℓ̂ considered: the floor of the ℓ̂ domain [v²/g]")
    length_limit: Optional[float] = described("longest ℓ̂ searched [v²/g]; null: no limit (exact on (0, ∞), the paper's thrust law)")
    longitudinal: CriticalLengthBranch
    lateral: CriticalLengthBranch
    asymptote: Optional[float] = described("(1+m̂)/(m̂ D/W): ℓ̂ of the high-speed asymptote (M+m)/K_L of Eq. (18) (paper's thrust law; null with a lag)")
    asymptote_ft: Optional[float]
    asymptote_m: Optional[float]
    drag_weight_source: Optional[Literal["quoted", "drag area"]]
    ballistic_ratio_source: Literal["given", "helicopter drag area", "assumed b = 1"]
    inputs: Optional[Inputs]
    length: Optional[float] = described("ℓ̂ of a tether given with --tether/--length")
    within_critical_length: Optional[bool] = described("that tether is shorter than the governing ℓc (null when not known: beyond the searched limit with no loss found)")
    stable: Optional[bool] = described("full verdict at that tether length (static and dynamic)")
    instability: Optional[list[Kind]]
    verdict: Optional[Verdict]
    assumptions: list[str] = described("the modelling assumptions these numbers rest on")
    warnings: list[str] = described("caveats on these numbers (e.g. a tether too long to be weightless)")


# -- simulate ---------------------------------------------------------------
@record
class IdentifiedRoot(Complex):
    """An exponent identified from the time history [1/time_unit]."""

    share: float = described("its share of the fitted signal over the window [-]")
    matched_mode: Optional[str] = described("the linear mode it matches within 10 % of |λ|; null: not a linear "
                                            "mode (nonlinear content such as the flight-path drift)")


@record
class SubsystemFit:
    """Measured (nonlinear simulation) against predicted (linear) eigenvalues of one subsystem."""

    measured: Optional[Complex] = described("dominant eigenvalue identified from the time history")
    predicted: Complex = described("dominant eigenvalue of the linear subsystem")
    predicted_mode: str
    relative_error: Optional[float]
    rate_error: Optional[float]
    frequency_error: Optional[float]
    identified: list[IdentifiedRoot] = described("every identified exponent, largest share first")
    predicted_all: list[Complex]
    fit_residual: Optional[float]
    excitation_share: Optional[float]
    fit_discarded: Optional[str] = described("why a fit was withdrawn (it measured no eigenvalue)")
    window: float = described("end of the fitted part of the run [time_unit]")


#: What a simulation showed (:data:`SimulationVerdict.kind`); :mod:`slingstab.simverdict` names them.
SimulationKind = Literal["decays", "grows", "nonlinear", "no-motion"]
#: A coordinate that can leave the linear range (:data:`Departure.state`).
DepartureState = Literal["gamma", "u", "delta", "swing"]


# The three records below are also the results themselves: slingstab.simverdict computes them
# (numpy in, plain floats out) and the document carries them as they are.
@record
class Departure:
    """The deviation from trim that left the linear range furthest."""

    #: ``"gamma"``, ``"u"``, ``"delta"`` (θ − θe) or ``"swing"`` (λ − π − φ, the load's sideways swing
    #: relative to the heading; a heading change itself is a rigid motion).
    state: DepartureState
    value: float = described("largest deviation [rad, or fraction of speed for u]")
    time: float = described("when it was reached [time_unit]")


@record
class SimulationVerdict:
    """What the run showed (see slingstab.simverdict)."""

    #: ``"decays"``, ``"grows"`` (a measured eigenvalue), ``"nonlinear"`` (the response left the linear
    #: range for another reason than a growing mode, or as the predicted growing mode but beyond what a
    #: fit can measure) or ``"no-motion"``.
    kind: SimulationKind
    #: One line for the user.
    text: str
    departure: Optional[Departure]
    #: Every excited subsystem's linear model is stable (nothing grows).
    linear_model_stable: bool
    unstable: bool = described("the measured motion grows, or grew beyond a fit where the linear model grows "
                               "(--fail-if-unstable exits 1)")

    @property
    def stable(self) -> Optional[bool]:
        """True (decays), False (grows) or None (no eigenvalue measured); the document's ``stable_in_simulation``."""
        return {"decays": True, "grows": False}.get(self.kind)


@record
class Drift:
    """The flight-path drift along the neutral rigid motion (γ̇ ∝ 1 − cos γ with the thrust along the path):
    not a mode and not a growth rate."""

    #: The coordinate that drifts: always the flight-path angle γ.
    state: Literal["gamma"]
    after_window: float = described("γ − γe where the measurement window ended [rad]")
    end: float = described("γ − γe at the end of the run [rad]")
    rate: Optional[float] = described("dγ/dt at the end of the run [rad/time_unit]")
    time: float = described("end of the run [time_unit]")


@record
class SimulateDocument(Document):
    """``slingstab simulate --json`` (eigenvalues in 1/time_unit)."""

    parameters: Parameters
    time_unit: TimeUnit
    v_over_g_s: Optional[float]
    inputs: Optional[Inputs]
    thrust_lag: ThrustLag = described(THRUST_LAG_HELP, default=0.0)
    subsystem: SubsystemName = described("the subsystem whose fit is repeated at the top level")
    measured: Optional[Complex]
    predicted: Complex
    predicted_mode: str
    relative_error: Optional[float]
    stable_in_simulation: Optional[bool] = described("null when no motion could be measured")
    verdict: SimulationVerdict
    subsystems: dict[str, SubsystemFit]
    perturbation: dict[str, float]
    duration: float
    duration_requested: float
    method: str
    rtol: float
    atol: float
    tension_min: float
    tension_max: float
    tension_trim: float
    tension_unit: Literal["load weight m g"]
    drift: Optional[Drift] = described("null when the longitudinal set is not excited or τ̂ = inf")
    slack: bool
    slack_time: Optional[float]
    stop: Optional[Literal["slack", "pole", "stall", "failed", "work"]] = described("why the run ended early")
    stop_time: Optional[float]
    stop_reason: Optional[str]
    warnings: list[str]
    files: list[str]


DOCUMENTS = {
    "modes": ModesDocument,
    "critical-length": CriticalLengthDocument,
    "simulate": SimulateDocument,
}


def json_schema(name: str) -> dict:
    """The JSON Schema of ``config`` (input) or of a ``--json`` document (output).

    The documents' schemas are pydantic's serialization-mode schemas of the dataclasses
    (``pydantic.TypeAdapter``); the class docstrings become the objects' descriptions
    (not that of a class made with ``record(describe=False)``).
    """
    if name == "config":
        from .config import Config

        schema = Config.model_json_schema(mode="validation")
        schema["title"] = "slingstab chart config"
    else:
        schema = adapter(name).json_schema(mode="serialization", schema_generator=_generator())
        schema["title"] = f"slingstab {name} --json"
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return schema


def adapter(name: str):
    """pydantic's ``TypeAdapter`` of the document of command ``name`` (its schema, validation, serialization).

    Made here, not by the caller: older pydantic (2.5) resolves a dataclass's postponed annotations
    (``Literal``, ``Verdict``, ...) in the namespace of the module that makes the adapter.
    """
    import pydantic

    return pydantic.TypeAdapter(DOCUMENTS[name])


def _generator():
    """pydantic's schema generator, describing each dataclass by its docstring as it does a model."""
    import inspect

    from pydantic.json_schema import GenerateJsonSchema

    class Generator(GenerateJsonSchema):
        def dataclass_schema(self, schema):
            out = super().dataclass_schema(schema)
            doc = schema["cls"]._schema_description
            if doc:  # pydantic < 2.7 does not describe stdlib dataclasses; later ones do, the same way
                out.setdefault("description", inspect.cleandoc(doc))
            else:  # later ones also read a docstring that record(describe=False) keeps out
                out.pop("description", None)
            return out

    return Generator
