"""The ``--json`` documents as pydantic models.

Every ``--json`` output is built as one of these models and serialized by it,
and ``slingstab schema NAME`` prints the JSON Schema generated from the same
model, so the schema and the output cannot drift apart.  Every document
carries ``schema_version`` (bumped on any incompatible change) and the
``slingstab_version`` that wrote it.

Units: nondimensional quantities use the paper's units (time v/g, length
v²/g); dimensional ones carry the unit in their name (``_ft``, ``_m``,
``_kg``, ``_s``) or in the document's ``time_unit``.
"""
from __future__ import annotations

import json
import math
from typing import Union, Literal, Optional

from pydantic import BaseModel, ConfigDict, Field

from . import __version__

SCHEMA_VERSION = 1

Verdict = Literal["stable", "static", "dynamic", "static+dynamic", "marginal"]
Kind = Literal["static", "dynamic"]
SubsystemName = Literal["longitudinal", "lateral"]
TimeUnit = Literal["s", "v/g"]


def num(x) -> Optional[float]:
    """A finite float or None (JSON has no inf or NaN)."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


class Model(BaseModel):
    model_config = ConfigDict(extra="forbid", json_schema_serialization_defaults_required=True)


class Document(Model):
    """Fields every ``--json`` document starts with."""

    schema_version: Literal[1] = Field(SCHEMA_VERSION, description="Version of this document's layout.")
    slingstab_version: str = Field(__version__, description="The slingstab that wrote it.")

    def dump(self) -> str:
        """The document as indented JSON text (never NaN or Infinity: they are not JSON)."""
        return json.dumps(_finite(self.model_dump(mode="json")), indent=2, ensure_ascii=False, allow_nan=False)


def _finite(x):
    """Undefined numbers (NaN, ±inf) become null, at any depth."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_finite(v) for v in x]
    return x


ThrustLag = Union[float, Literal["inf"]]
THRUST_LAG_HELP = "τ̂ = τ g/v, lag of the thrust axes behind the flight path [-]: 0 = the paper, \"inf\" = inertial axes"


class Complex(Model):
    """A complex number; eigenvalues are always given this way."""

    real: float
    imag: float

    @classmethod
    def of(cls, z, scale: float = 1.0) -> "Complex":
        return cls(real=float(z.real) / scale, imag=float(z.imag) / scale)


class Parameters(Model):
    """The four nondimensional numbers of the point."""

    mass_ratio: float = Field(description="m̂ = m/M")
    length: Optional[float] = Field(description="ℓ̂ = ℓ g/v² (null when not given)")
    drag_weight: float = Field(description="load D/W = tan θe")
    ballistic_ratio: float = Field(description="b = (K_H/M)/(K_L/m)")
    theta_e_deg: float = Field(description="trail angle θe [deg]")


class Inputs(Model):
    """The dimensional inputs, echoed in SI units (null when not given)."""

    helicopter_mass_kg: float
    load_mass_kg: float
    speed_m_s: float
    speed_kt: float
    tether_length_m: Optional[float]
    tether_length_ft: Optional[float]
    load_drag_area_m2: Optional[float]
    helicopter_drag_area_m2: Optional[float]
    drag_weight_quoted: Optional[float] = Field(description="D/W as quoted (e.g. the paper's 1.54 for the CH-54)")
    drag_weight_from_area: Optional[float] = Field(description="D/W from the load drag area at this density")
    air_density_kg_m3: float
    gravity_m_s2: float
    v_over_g_s: float = Field(description="the paper's unit of time v/g [s]")
    v2_over_g_m: float = Field(description="the paper's unit of length v²/g [m]")


# -- modes ------------------------------------------------------------------
class Eigenvalue(Complex):
    """One eigenvalue [1/time_unit] with its damp()-style data and mode shape."""

    mode: str
    structural: bool = Field(description="the exact zero of a rigid mode, never an instability")
    damping_ratio: Optional[float]
    natural_frequency: float = Field(description="|λ| [rad/time_unit]")
    period: Optional[float] = Field(description="2π/|Im λ| [time_unit]")
    time_to_double: Optional[float]
    time_to_half: Optional[float]
    shape: dict[str, Complex] = Field(description="eigenvector, largest component 1; q, r per time_unit")


class SubsystemModes(Model):
    states: list[str]
    eigenvalues: list[Eigenvalue]
    stable: bool
    instability: list[Kind]
    verdict: Verdict
    matrix: Optional[list[list[float]]] = Field(
        None, description="the state matrix A (x' = A x, rates and time in time_unit); with --matrices only")


class ModesDocument(Document):
    """``slingstab modes --json``."""

    parameters: Parameters
    time_unit: TimeUnit = Field(description="unit of time of every eigenvalue, frequency and period")
    v_over_g_s: Optional[float] = Field(description="v/g [s] with dimensional inputs")
    inputs: Optional[Inputs] = Field(description="dimensional inputs when given")
    thrust_lag: ThrustLag = Field(0.0, description=THRUST_LAG_HELP)
    longitudinal: SubsystemModes
    lateral: SubsystemModes
    stable: bool
    instability: list[Kind]
    verdict: Verdict


# -- critical-length --------------------------------------------------------
class LengthLoss(Model):
    """Where stability is lost along ℓ̂ (thrust lag)."""

    length: float = Field(description="ℓ̂ [v²/g]")
    kind: Literal["static", "dynamic", "static+dynamic"]


class CriticalLengthBranch(Model):
    """The static-stability boundary of one subsystem."""

    critical_length: Optional[float] = Field(
        description="ℓ̂c [v²/g]; null with a thrust lag when stable up to length_limit")
    critical_length_ft: Optional[float] = None
    critical_length_m: Optional[float] = None
    equation: str = Field(description="where the value comes from")
    stable_intervals: Optional[list[list[Optional[float]]]] = Field(
        None, description="with a thrust lag: every stable ℓ̂ interval up to length_limit")
    losses: Optional[list[LengthLoss]] = Field(
        None, description="with a thrust lag: each ℓ̂ where stability is lost and the kind beyond it")


class CriticalLengthDocument(Document):
    """``slingstab critical-length --json``.

    The flat ``critical_length*`` keys are always the *governing* (shortest,
    hence safe) length; the two subsystems' own values are in ``longitudinal``
    and ``lateral``.
    """

    mass_ratio: float
    drag_weight: float
    theta_e_deg: float
    ballistic_ratio: float
    critical_length: Optional[float] = Field(
        description="governing (shortest) ℓ̂c [v²/g]; null with a thrust lag when stable up to length_limit")
    critical_length_ft: Optional[float] = Field(description="governing ℓc [ft] (dimensional inputs)")
    critical_length_m: Optional[float] = Field(description="governing ℓc [m] (dimensional inputs)")
    governing: SubsystemName = Field(description="the subsystem whose boundary is the shortest")
    thrust_lag: ThrustLag = Field(0.0, description=THRUST_LAG_HELP)
    length_limit: Optional[float] = Field(None, description="with a thrust lag: longest ℓ̂ searched [v²/g]")
    longitudinal: CriticalLengthBranch
    lateral: CriticalLengthBranch
    asymptote: Optional[float] = Field(
        description="(1+m̂)/(m̂ D/W): ℓ̂ of the high-speed asymptote (M+m)/K_L (paper's thrust law; null with a lag)")
    asymptote_ft: Optional[float]
    asymptote_m: Optional[float]
    drag_weight_source: Optional[Literal["quoted", "drag area"]]
    ballistic_ratio_source: Literal["given", "helicopter drag area", "assumed b = 1"]
    inputs: Optional[Inputs]
    length: Optional[float] = Field(description="ℓ̂ of a tether given with --tether/--length")
    within_critical_length: Optional[bool] = Field(description="that tether is shorter than the governing ℓc")
    stable: Optional[bool] = Field(description="full verdict at that tether length (static and dynamic)")
    instability: Optional[list[Kind]]
    verdict: Optional[Verdict]


# -- simulate ---------------------------------------------------------------
class SubsystemFit(Model):
    """Measured (nonlinear simulation) against predicted (linear) eigenvalues of one subsystem."""

    measured: Optional[Complex] = Field(description="dominant eigenvalue identified from the time history")
    predicted: Complex = Field(description="dominant eigenvalue of the linear subsystem")
    predicted_mode: str
    relative_error: Optional[float]
    rate_error: Optional[float]
    frequency_error: Optional[float]
    identified: list[Complex]
    predicted_all: list[Complex]
    fit_residual: Optional[float]
    excitation_share: Optional[float]
    fit_discarded: Optional[str] = Field(description="why a fit was withdrawn (it measured no eigenvalue)")


class Departure(Model):
    """The deviation from trim that left the linear range furthest."""

    state: Literal["gamma", "u", "delta", "swing"]
    value: float = Field(description="largest deviation [rad, or fraction of speed for u]")
    time: float = Field(description="when it was reached [time_unit]")


class SimulationVerdict(Model):
    """What the run showed (see slingstab.simverdict)."""

    kind: Literal["decays", "grows", "nonlinear", "no-motion"]
    text: str
    departure: Optional[Departure]
    linear_model_stable: bool


class SimulateDocument(Document):
    """``slingstab simulate --json`` (eigenvalues in 1/time_unit)."""

    parameters: Parameters
    time_unit: TimeUnit
    v_over_g_s: Optional[float]
    inputs: Optional[Inputs]
    thrust_lag: ThrustLag = Field(0.0, description=THRUST_LAG_HELP)
    subsystem: SubsystemName = Field(description="the subsystem whose fit is repeated at the top level")
    measured: Optional[Complex]
    predicted: Complex
    predicted_mode: str
    relative_error: Optional[float]
    stable_in_simulation: Optional[bool] = Field(description="null when no motion could be measured")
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
    slack: bool
    slack_time: Optional[float]
    stop_reason: Optional[str]
    warnings: list[str]
    files: list[str]


DOCUMENTS = {
    "modes": ModesDocument,
    "critical-length": CriticalLengthDocument,
    "simulate": SimulateDocument,
}


def json_schema(name: str) -> dict:
    """The JSON Schema of ``config`` (input) or of a ``--json`` document (output)."""
    if name == "config":
        from .config import Config

        schema = Config.model_json_schema(mode="validation")
        schema["title"] = "slingstab chart config"
    else:
        schema = DOCUMENTS[name].model_json_schema(mode="serialization")
        schema["title"] = f"slingstab {name} --json"
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return schema
