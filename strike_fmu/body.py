"""Axisymmetric body built from coaxial segments: exact mass properties, outline and strips.

The axial coordinate ``s`` (m) runs from the nose tip (``s = 0``) to the tail (``s = L``).
Hull segments (:class:`Nose`, :class:`Cylinder`, :class:`Taper`) stack from the nose backwards;
:class:`Fins` and :class:`Insert` are placed at a given ``s``.

Every hull segment has an analytic radius profile ``r(s)``:

- cylinder and taper (conical frustum) and cone nose: ``r`` linear in ``s``;
- hemisphere and tangent-ogive nose: a circular arc, ``r = sqrt(rho^2 - x^2) - a`` with
  ``x`` the distance ahead of the nose base, ``rho`` the arc radius and ``a = rho - R``
  (``a = 0`` for the hemisphere).

Integrals of the profile (volume, first and second axial moments, ``∫ r^4``) are evaluated
per segment with Gauss–Legendre quadrature of order :data:`GAUSS_ORDER`: on linear segments
every integrand is a polynomial of degree <= 4 in ``s``, so the rule is exact; on arc
segments the integration variable is the arc angle ``phi`` (``x = rho sin phi``), in which the
integrands are low-order trigonometric polynomials, integrated to rounding error. Lateral
(side) areas use closed forms. The tests check all of this against closed forms to 1e-12.

Mass model: each hull segment and the fins are homogeneous solids of the segment's density;
an :class:`Insert` adds mass (ballast) inside the hull without adding volume. For a body with
rotational symmetry (solid of revolution, and fin sets of three or more equally spaced fins)
the transverse moment of inertia about a point of the axis is ``∫ x^2 dm + J1 / 2`` with
``x`` the axial distance, which is how ``J2 = J3`` is composed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence, Union

import numpy as np

NOSE_SHAPES = ("flat", "hemisphere", "ogive", "cone")
GAUSS_ORDER = 24
"""Gauss–Legendre points per integration piece (exact for polynomials of degree <= 47)."""

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(GAUSS_ORDER)
_RELATIVE_TOLERANCE = 1e-9
"""Relative tolerance for geometric matching (radius continuity, hemisphere length)."""


# ----------------------------------------------------------------------------------------
# input checks
# ----------------------------------------------------------------------------------------
def _is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, bool
    )


def _require(owner: str, name: str, value, unit: str, *, allow_zero: bool = False) -> float:
    """Return ``value`` as float if it is finite and > 0 (or >= 0); else raise ValueError."""
    if not _is_number(value) or not math.isfinite(value) or value < 0 or (
        value == 0 and not allow_zero
    ):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(
            f"{owner}.{name} = {value!r} is not allowed: must be a finite number {bound} {unit}"
        )
    return float(value)


# ----------------------------------------------------------------------------------------
# segments
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Nose:
    """Nose segment (first segment of the hull).

    Parameters
    ----------
    shape : str
        One of :data:`NOSE_SHAPES`: ``"flat"`` (a flat face, zero length), ``"hemisphere"``,
        ``"ogive"`` (tangent ogive) or ``"cone"``.
    length : float or None
        Axial length (m). ``None`` derives it: 0 for ``flat``, ``radius`` for ``hemisphere``.
        Required for ``ogive`` (>= ``radius``; equal gives a hemisphere) and ``cone`` (> 0).
    radius : float
        Base radius (m), where the nose joins the next segment.
    density : float
        Material density (kg/m^3).
    """

    shape: str
    length: float | None
    radius: float
    density: float

    def __post_init__(self) -> None:
        if self.shape not in NOSE_SHAPES:
            raise ValueError(
                f"Nose.shape = {self.shape!r} is not allowed: must be one of "
                + ", ".join(repr(s) for s in NOSE_SHAPES)
            )
        radius = _require("Nose", "radius", self.radius, "m")
        density = _require("Nose", "density", self.density, "kg/m^3")
        length = self.length
        if self.shape == "flat":
            if length is not None and (not _is_number(length) or length != 0):
                raise ValueError(
                    f"Nose.length = {length!r} is not allowed for a flat nose: must be 0 or None"
                )
            length = 0.0
        elif self.shape == "hemisphere":
            if length is None:
                length = radius
            length = _require("Nose", "length", length, "m")
            if abs(length - radius) > _RELATIVE_TOLERANCE * radius:
                raise ValueError(
                    f"Nose.length = {length!r} is not allowed for a hemisphere: must equal "
                    f"Nose.radius = {radius!r} m (or be None)"
                )
            length = radius
        else:
            if length is None:
                raise ValueError(
                    f"Nose.length = None is not allowed for a {self.shape} nose: must be a "
                    "finite number > 0 m"
                )
            length = _require("Nose", "length", length, "m")
            if self.shape == "ogive" and length < radius * (1.0 - _RELATIVE_TOLERANCE):
                raise ValueError(
                    f"Nose.length = {length!r} is not allowed for a tangent ogive: must be >= "
                    f"Nose.radius = {radius!r} m"
                )
            if self.shape == "ogive":
                length = max(length, radius)
        object.__setattr__(self, "length", float(length))
        object.__setattr__(self, "radius", radius)
        object.__setattr__(self, "density", density)


@dataclass(frozen=True)
class Cylinder:
    """Right circular cylinder segment.

    Parameters
    ----------
    length : float
        Axial length (m).
    radius : float
        Radius (m).
    density : float
        Material density (kg/m^3).
    """

    length: float
    radius: float
    density: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _require("Cylinder", "length", self.length, "m"))
        object.__setattr__(self, "radius", _require("Cylinder", "radius", self.radius, "m"))
        object.__setattr__(
            self, "density", _require("Cylinder", "density", self.density, "kg/m^3")
        )


@dataclass(frozen=True)
class Taper:
    """Conical frustum segment (boat-tail, tapered tail or a cone closing the tail).

    Parameters
    ----------
    length : float
        Axial length (m).
    radius_front, radius_back : float
        Radius (m) at the front (nose side) and back; either may be 0, not both.
    density : float
        Material density (kg/m^3).
    """

    length: float
    radius_front: float
    radius_back: float
    density: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _require("Taper", "length", self.length, "m"))
        front = _require("Taper", "radius_front", self.radius_front, "m", allow_zero=True)
        back = _require("Taper", "radius_back", self.radius_back, "m", allow_zero=True)
        if front == 0 and back == 0:
            raise ValueError(
                "Taper.radius_back = 0.0 is not allowed together with Taper.radius_front = 0.0: "
                "at least one radius must be > 0 m"
            )
        object.__setattr__(self, "radius_front", front)
        object.__setattr__(self, "radius_back", back)
        object.__setattr__(self, "density", _require("Taper", "density", self.density, "kg/m^3"))


@dataclass(frozen=True)
class Fins:
    """A set of ``count`` equally spaced flat trapezoidal fins on the hull.

    In the meridian plane of each fin, the fin covers, at axial position ``s``, the radial
    interval ``[r(s), r(s) + h(s)]`` above the hull surface: ``h`` rises linearly from 0 at
    the root leading edge to ``span`` at the tip leading edge and stays ``span`` to the
    trailing edge. Root and tip trailing edges are both at ``leading_edge_s + root_chord``
    (unswept trailing edge, swept leading edge). On a tapered hull the tip edge is parallel to
    the hull line; the planform area is always ``span (root_chord + tip_chord) / 2``.

    Parameters
    ----------
    count : int
        Number of fins (>= 3, so that ``J2 = J3``).
    root_chord, tip_chord : float
        Chords (m); ``0 <= tip_chord <= root_chord``.
    span : float
        Fin height (m) measured radially from the hull surface.
    thickness : float
        Plate thickness (m).
    leading_edge_s : float
        Axial position ``s`` (m) of the root leading edge.
    density : float
        Fin material density (kg/m^3).
    """

    count: int
    root_chord: float
    tip_chord: float
    span: float
    thickness: float
    leading_edge_s: float
    density: float

    def __post_init__(self) -> None:
        if (
            isinstance(self.count, bool)
            or not isinstance(self.count, (int, np.integer))
            or self.count < 3
        ):
            raise ValueError(
                f"Fins.count = {self.count!r} is not allowed: must be an integer >= 3 "
                "(equally spaced fin sets of 3 or more keep J2 = J3)"
            )
        root = _require("Fins", "root_chord", self.root_chord, "m")
        tip = _require("Fins", "tip_chord", self.tip_chord, "m", allow_zero=True)
        if tip > root:
            raise ValueError(
                f"Fins.tip_chord = {tip!r} is not allowed: must be <= Fins.root_chord = {root!r} m"
            )
        object.__setattr__(self, "count", int(self.count))
        object.__setattr__(self, "root_chord", root)
        object.__setattr__(self, "tip_chord", tip)
        object.__setattr__(self, "span", _require("Fins", "span", self.span, "m"))
        object.__setattr__(self, "thickness", _require("Fins", "thickness", self.thickness, "m"))
        object.__setattr__(
            self,
            "leading_edge_s",
            _require("Fins", "leading_edge_s", self.leading_edge_s, "m", allow_zero=True),
        )
        object.__setattr__(self, "density", _require("Fins", "density", self.density, "kg/m^3"))

    @property
    def trailing_edge_s(self) -> float:
        """Axial position (m) of the (root and tip) trailing edge."""
        return self.leading_edge_s + self.root_chord

    @property
    def planform_area(self) -> float:
        """Planform area of one fin (m^2)."""
        return 0.5 * self.span * (self.root_chord + self.tip_chord)

    def height(self, s: np.ndarray) -> np.ndarray:
        """Fin height ``h(s)`` above the hull surface (m) at axial positions ``s`` (m)."""
        s = np.asarray(s, dtype=float)
        sweep = self.root_chord - self.tip_chord
        if sweep > 0:
            h = self.span * np.clip((s - self.leading_edge_s) / sweep, 0.0, 1.0)
        else:
            h = np.full_like(s, self.span)
        inside = (s >= self.leading_edge_s) & (s <= self.trailing_edge_s)
        return np.where(inside, h, 0.0)


@dataclass(frozen=True)
class Insert:
    """Dense insert (ballast) inside the hull: a point mass or a short solid cylinder.

    The insert adds ``mass`` to the body without changing its volume (``mass`` is the excess
    over the hull material it replaces).

    Parameters
    ----------
    mass : float
        Added mass (kg), > 0.
    s_center : float
        Axial position of its centre (m).
    length, radius : float
        Size of the solid cylinder (m); 0 and 0 give a point mass on the axis.
    """

    mass: float
    s_center: float
    length: float = 0.0
    radius: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", _require("Insert", "mass", self.mass, "kg"))
        object.__setattr__(
            self, "s_center", _require("Insert", "s_center", self.s_center, "m", allow_zero=True)
        )
        object.__setattr__(
            self, "length", _require("Insert", "length", self.length, "m", allow_zero=True)
        )
        object.__setattr__(
            self, "radius", _require("Insert", "radius", self.radius, "m", allow_zero=True)
        )


Segment = Union[Nose, Cylinder, Taper, Fins, Insert]
HULL_SEGMENTS = (Nose, Cylinder, Taper)


# ----------------------------------------------------------------------------------------
# hull pieces: positioned profiles with exact quadrature
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _LinearPiece:
    """Hull piece with ``r`` linear in ``s`` (cylinder, frustum, cone)."""

    s_start: float
    s_end: float
    r_start: float
    r_end: float
    density: float

    def radius(self, s: np.ndarray) -> np.ndarray:
        t = (s - self.s_start) / (self.s_end - self.s_start)
        return self.r_start + (self.r_end - self.r_start) * t

    def quadrature(self, a: float, b: float):
        """Nodes ``s``, radii ``r`` and weights ``w`` with ``∫_a^b f ds = Σ w f(s, r)``."""
        half = 0.5 * (b - a)
        s = 0.5 * (a + b) + half * _GAUSS_X
        return s, self.radius(s), half * _GAUSS_W

    def side_area(self, a: float, b: float) -> float:
        ra, rb = float(self.radius(a)), float(self.radius(b))
        return math.pi * (ra + rb) * math.hypot(b - a, rb - ra)


@dataclass(frozen=True)
class _ArcPiece:
    """Hull piece whose profile is a circular arc ending tangent to the axis direction.

    ``r(s) = sqrt(rho^2 - x^2) - offset`` with ``x = s_end - s``; ``offset = rho - R``.
    Hemisphere: ``rho = R``, ``offset = 0``. Tangent ogive of length l: ``rho = (R^2 + l^2)/(2R)``.
    """

    s_start: float
    s_end: float
    arc_radius: float
    offset: float
    density: float

    def _angle(self, s: float) -> float:
        return math.asin(min(max((self.s_end - s) / self.arc_radius, -1.0), 1.0))

    def radius(self, s: np.ndarray) -> np.ndarray:
        x = self.s_end - s
        r = np.sqrt(np.maximum(self.arc_radius**2 - x * x, 0.0)) - self.offset
        return np.maximum(r, 0.0)

    def quadrature(self, a: float, b: float):
        """Nodes ``s``, radii ``r`` and weights ``w`` with ``∫_a^b f ds = Σ w f(s, r)``.

        Integrates in the arc angle ``phi`` (``s_end - s = rho sin phi``), where the profile
        is smooth even at a hemisphere's tip.
        """
        phi_a, phi_b = self._angle(a), self._angle(b)
        half = 0.5 * (phi_a - phi_b)
        phi = 0.5 * (phi_a + phi_b) + half * _GAUSS_X
        s = self.s_end - self.arc_radius * np.sin(phi)
        cos_phi = np.cos(phi)
        r = self.arc_radius * cos_phi - self.offset
        return s, r, half * _GAUSS_W * self.arc_radius * cos_phi

    def side_area(self, a: float, b: float) -> float:
        # ∫ 2π r sqrt(1 + r'^2) ds = 2π ρ ∫ (ρ cos φ - offset) dφ
        phi_a, phi_b = self._angle(a), self._angle(b)
        return 2.0 * math.pi * self.arc_radius * ((b - a) - self.offset * (phi_a - phi_b))


_Piece = Union[_LinearPiece, _ArcPiece]


def _nose_piece(nose: Nose) -> _Piece | None:
    """The positioned hull piece of a nose (None for a flat nose)."""
    R, l = nose.radius, nose.length
    if nose.shape == "flat":
        return None
    if nose.shape == "cone":
        return _LinearPiece(0.0, l, 0.0, R, nose.density)
    if nose.shape == "hemisphere":
        return _ArcPiece(0.0, R, R, 0.0, nose.density)
    rho = (R * R + l * l) / (2.0 * R)
    return _ArcPiece(0.0, l, rho, rho - R, nose.density)


def _quadrature(pieces: Sequence[_Piece], a: float, b: float, breaks: Sequence[float] = ()):
    """Quadrature nodes over ``[a, b]`` split at piece boundaries and at ``breaks``.

    Returns ``(s, r, w, density)`` arrays: ``∫_a^b f(s, r(s)) ds = Σ w f(s, r)``.
    """
    out_s, out_r, out_w, out_rho = [], [], [], []
    for piece in pieces:
        lo, hi = max(a, piece.s_start), min(b, piece.s_end)
        if hi <= lo:
            continue
        cuts = [lo] + sorted(x for x in breaks if lo < x < hi) + [hi]
        for c0, c1 in zip(cuts[:-1], cuts[1:]):
            s, r, w = piece.quadrature(c0, c1)
            out_s.append(s)
            out_r.append(r)
            out_w.append(w)
            out_rho.append(np.full_like(s, piece.density))
    if not out_s:
        empty = np.zeros(0)
        return empty, empty, empty, empty
    return (np.concatenate(out_s), np.concatenate(out_r), np.concatenate(out_w),
            np.concatenate(out_rho))


def _side_area(pieces: Sequence[_Piece], a: float, b: float) -> float:
    """Exact lateral hull area (m^2) between ``s = a`` and ``s = b``."""
    total = 0.0
    for piece in pieces:
        lo, hi = max(a, piece.s_start), min(b, piece.s_end)
        if hi > lo:
            total += piece.side_area(lo, hi)
    return total


def _radius_at(pieces: Sequence[_Piece], length: float, s) -> np.ndarray:
    s = np.asarray(s, dtype=float)
    r = np.zeros_like(s)
    for piece in pieces:
        inside = (s >= piece.s_start) & (s <= piece.s_end)
        if np.any(inside):
            r = np.where(inside, piece.radius(np.where(inside, s, piece.s_start)), r)
    return np.where((s >= 0.0) & (s <= length), r, 0.0)


def _fin_breaks(fins: Fins) -> tuple[float, ...]:
    return (fins.leading_edge_s, fins.trailing_edge_s - fins.tip_chord, fins.trailing_edge_s)


def _fin_quadrature(pieces, fins: Fins, a: float, b: float):
    """Nodes over ``[a, b] ∩ fin`` with the fin height: ``(s, r_hull, h, w)``."""
    lo, hi = max(a, fins.leading_edge_s), min(b, fins.trailing_edge_s)
    if hi <= lo:
        empty = np.zeros(0)
        return empty, empty, empty, empty
    s, r, w, _ = _quadrature(pieces, lo, hi, _fin_breaks(fins))
    return s, r, fins.height(s), w


# ----------------------------------------------------------------------------------------
# strips
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Strips:
    """Equal-length axial strips of a body (contiguous float64 arrays, shape ``(n,)``).

    Attributes
    ----------
    s_front, s_back, s_mid : ndarray
        Axial positions (m) of the strip's front (nose side), back and middle.
    length : ndarray
        Strip length (m).
    eta, eta_front, eta_back : ndarray
        ``s_cm - s`` (m) at the middle, front and back; positive towards the nose.
    radius_front, radius_back, radius : ndarray
        Hull radius (m) at the front, back and middle.
    volume : ndarray
        Exact hull volume plus fin volume in the strip (m^3).
    centroid_eta : ndarray
        ``eta`` (m) of the strip volume's centroid.
    side_area : ndarray
        Exact lateral hull surface area in the strip (m^2).
    frontal_area_fwd : ndarray
        Area facing the nose direction (m^2): ``pi max(r_back^2 - r_front^2, 0)`` plus the
        flat nose face on the first strip.
    frontal_area_aft : ndarray
        Area facing the tail direction (m^2): ``pi max(r_front^2 - r_back^2, 0)`` plus the
        flat base face on the last strip.
    fin_area : ndarray
        Planform area (m^2) of all fins inside the strip.
    projected_centroid_eta : ndarray
        ``eta`` (m) of the centroid of the strip's projected (meridian) area ``∫ 2 r ds``, where
        cross-flow loads act; the strip middle where the area is zero.
    fin_centroid_eta : ndarray
        ``eta`` (m) of the centroid of the fin planform inside the strip; the strip middle
        where there is no fin.
    """

    s_front: np.ndarray
    s_back: np.ndarray
    s_mid: np.ndarray
    length: np.ndarray
    eta: np.ndarray
    eta_front: np.ndarray
    eta_back: np.ndarray
    radius_front: np.ndarray
    radius_back: np.ndarray
    radius: np.ndarray
    volume: np.ndarray
    centroid_eta: np.ndarray
    side_area: np.ndarray
    frontal_area_fwd: np.ndarray
    frontal_area_aft: np.ndarray
    fin_area: np.ndarray
    projected_centroid_eta: np.ndarray
    fin_centroid_eta: np.ndarray

    @property
    def n(self) -> int:
        """Number of strips."""
        return int(self.s_mid.shape[0])


# ----------------------------------------------------------------------------------------
# body
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Body:
    """An axisymmetric rigid body with exact mass properties (build with :func:`build_body`).

    Attributes
    ----------
    name, description : str
        Identifier and free text.
    segments : tuple
        The segments it was built from.
    mass : float
        Total mass (kg).
    volume : float
        Displaced volume, hull plus fins (m^3).
    length : float
        Hull length L (m), nose tip to tail.
    diameter : float
        Maximum hull diameter (m), fins excluded.
    s_cm, s_cv : float
        Axial positions (m, from the nose tip) of the centre of mass and of volume.
    chi : float
        ``s_cv - s_cm`` (m); positive when the centre of mass is nearer the nose.
    inertia_axial : float
        J1, moment of inertia about the body axis (kg m^2).
    inertia_transverse : float
        J2 = J3, about a transverse axis through the centre of mass (kg m^2).
    nose_shape : str
        One of :data:`NOSE_SHAPES`.
    nose_length, nose_radius : float
        Nose length and base radius (m).
    base_radius : float
        Hull radius at ``s = L`` (m); 0 for a closed tail.
    front_face_area, base_area : float
        Flat faces at ``s = 0`` and ``s = L`` (m^2).
    side_area : float
        Lateral hull surface area (m^2), faces excluded.
    fin_count : int
        Number of fins (0 without fins).
    fin_span, fin_root_chord, fin_tip_chord, fin_thickness : float
        Fin dimensions (m); 0 without fins.
    fin_planform_area : float
        Planform area of one fin (m^2).
    fin_aspect_ratio : float
        Aspect ratio of two opposite fins taken as one wing, ``(2 span)^2 / (2 planform)``
        (dimensionless); 0 without fins.
    provenance : dict
        Item -> text saying whether the value is published or estimated, and its source.
    """

    name: str
    description: str
    segments: tuple
    mass: float
    volume: float
    length: float
    diameter: float
    s_cm: float
    s_cv: float
    chi: float
    inertia_axial: float
    inertia_transverse: float
    nose_shape: str
    nose_length: float
    nose_radius: float
    base_radius: float
    front_face_area: float
    base_area: float
    side_area: float
    fin_count: int
    fin_span: float
    fin_root_chord: float
    fin_tip_chord: float
    fin_thickness: float
    fin_planform_area: float
    fin_aspect_ratio: float
    provenance: dict = field(default_factory=dict)
    _pieces: tuple = field(default=(), repr=False, compare=False)
    _fins: Fins | None = field(default=None, repr=False, compare=False)

    @property
    def fins(self) -> Fins | None:
        """The fin set, or None."""
        return self._fins

    def radius_at(self, s):
        """Hull radius (m) at axial positions ``s`` (m); 0 outside ``[0, L]``.

        Fins are not included. Accepts a scalar (returns float) or an array.
        """
        r = _radius_at(self._pieces, self.length, s)
        return float(r) if r.ndim == 0 else r

    def outline(self, n: int = 200) -> tuple[np.ndarray, np.ndarray]:
        """Closed hull profile ``(s, r)`` (m) from the nose tip on the axis to the tail axis.

        ``n`` points are spread evenly over ``[0, L]`` plus every segment joint; the polyline
        starts at ``(0, 0)`` and ends at ``(L, 0)`` (flat faces become vertical edges), so it
        can be mirrored (``-r``) and drawn.
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
            raise ValueError(f"outline n = {n!r} is not allowed: must be an integer >= 2")
        joints = [p.s_start for p in self._pieces] + [self.length]
        s = np.unique(np.concatenate([np.linspace(0.0, self.length, int(n)), joints]))
        r = np.asarray(_radius_at(self._pieces, self.length, s))
        if r[0] > 0:
            s, r = np.concatenate([[0.0], s]), np.concatenate([[0.0], r])
        if r[-1] > 0:
            s, r = np.concatenate([s, [self.length]]), np.concatenate([r, [0.0]])
        return s, r

    def fin_outline(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Fin planform in the meridian plane as closed ``(s, r)`` polygons (m); [] if none.

        One polygon (the fin above the hull at ``r > 0``); mirror it for the opposite fin.
        """
        fins = self._fins
        if fins is None:
            return []
        le, te = fins.leading_edge_s, fins.trailing_edge_s
        joints = [p.s_start for p in self._pieces if le < p.s_start < te]
        root_s = np.unique(np.concatenate([np.linspace(le, te, 9), joints]))
        root_r = np.asarray(_radius_at(self._pieces, self.length, root_s))
        tip_s = np.unique(np.concatenate([np.linspace(te - fins.tip_chord, te, 9),
                                          [p for p in joints if p > te - fins.tip_chord]]))
        tip_r = np.asarray(_radius_at(self._pieces, self.length, tip_s)) + fins.span
        s = np.concatenate([root_s, tip_s[::-1], root_s[:1]])
        r = np.concatenate([root_r, tip_r[::-1], root_r[:1]])
        return [(s, r)]

    def strips(self, n: int) -> Strips:
        """Split ``[0, L]`` into ``n`` equal strips with exact per-strip integrals."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"strips n = {n!r} is not allowed: must be an integer >= 1")
        n = int(n)
        edges = np.linspace(0.0, self.length, n + 1)
        front, back = edges[:-1].copy(), edges[1:].copy()
        mid = 0.5 * (front + back)
        r_front = np.asarray(_radius_at(self._pieces, self.length, front))
        r_back = np.asarray(_radius_at(self._pieces, self.length, back))
        r_mid = np.asarray(_radius_at(self._pieces, self.length, mid))
        volume = np.zeros(n)
        moment = np.zeros(n)
        side = np.zeros(n)
        fin_area = np.zeros(n)
        projected_s = mid.copy()
        fin_s = mid.copy()
        fins = self._fins
        for i in range(n):
            s, r, w, _ = _quadrature(self._pieces, front[i], back[i])
            dv = w * math.pi * r * r
            volume[i] = dv.sum()
            moment[i] = (dv * s).sum()
            projected = float((w * r).sum())
            if projected > 0.0:
                projected_s[i] = float((w * r * s).sum()) / projected
            side[i] = _side_area(self._pieces, front[i], back[i])
            if fins is not None:
                fs, _, fh, fw = _fin_quadrature(self._pieces, fins, front[i], back[i])
                da = fw * fh
                fin_area[i] = fins.count * da.sum()
                if da.sum() > 0.0:
                    fin_s[i] = float((da * fs).sum() / da.sum())
                volume[i] += fins.count * fins.thickness * da.sum()
                moment[i] += fins.count * fins.thickness * (da * fs).sum()
        centroid_s = np.where(volume > 0, moment / np.where(volume > 0, volume, 1.0), mid)
        fwd = math.pi * np.maximum(r_back**2 - r_front**2, 0.0)
        aft = math.pi * np.maximum(r_front**2 - r_back**2, 0.0)
        fwd[0] += self.front_face_area
        aft[-1] += self.base_area

        def arr(x):
            return np.ascontiguousarray(x, dtype=np.float64)

        return Strips(
            s_front=arr(front), s_back=arr(back), s_mid=arr(mid), length=arr(back - front),
            eta=arr(self.s_cm - mid), eta_front=arr(self.s_cm - front),
            eta_back=arr(self.s_cm - back),
            radius_front=arr(r_front), radius_back=arr(r_back), radius=arr(r_mid),
            volume=arr(volume), centroid_eta=arr(self.s_cm - centroid_s), side_area=arr(side),
            frontal_area_fwd=arr(fwd), frontal_area_aft=arr(aft), fin_area=arr(fin_area),
            projected_centroid_eta=arr(self.s_cm - projected_s),
            fin_centroid_eta=arr(self.s_cm - fin_s),
        )


# ----------------------------------------------------------------------------------------
# builder
# ----------------------------------------------------------------------------------------
def _front_back_radius(seg) -> tuple[float, float]:
    """Front and back radius (m) of a Cylinder or Taper."""
    if isinstance(seg, Cylinder):
        return seg.radius, seg.radius
    return seg.radius_front, seg.radius_back


def _hull_pieces(segments) -> tuple[list, float]:
    """Positioned hull pieces and the hull length (m); checks order and radius continuity."""
    pieces: list = []
    s = 0.0
    previous_back: float | None = None
    for i, seg in enumerate(segments):
        if not isinstance(seg, HULL_SEGMENTS):
            continue
        kind = type(seg).__name__
        if isinstance(seg, Nose):
            if i != 0:
                raise ValueError(
                    f"segments[{i}] (Nose) is not allowed there: a Nose must be segments[0]"
                )
            piece = _nose_piece(seg)
            if piece is not None:
                pieces.append(piece)
            s = seg.length
            previous_back = seg.radius
            continue
        front, back = _front_back_radius(seg)
        if previous_back is not None:
            scale = max(previous_back, front)
            if abs(front - previous_back) > _RELATIVE_TOLERANCE * scale:
                name = "radius" if isinstance(seg, Cylinder) else "radius_front"
                raise ValueError(
                    f"segments[{i}] ({kind}).{name} = {front!r} m is not allowed: must equal the "
                    f"radius {previous_back!r} m of the segment it attaches to (s = {s!r} m)"
                )
            front = previous_back
        if isinstance(seg, Cylinder):
            pieces.append(_LinearPiece(s, s + seg.length, front, front, seg.density))
        else:
            pieces.append(_LinearPiece(s, s + seg.length, front, back, seg.density))
        s += seg.length
        previous_back = back
    if not pieces:
        raise ValueError(
            "segments has no hull segment of positive length: allowed are Nose (not flat), "
            "Cylinder and Taper"
        )
    return pieces, s


def build_body(
    name: str,
    segments: Sequence[Segment],
    description: str = "",
    provenance: dict | None = None,
) -> Body:
    """Build a :class:`Body` from segments and compute its exact mass properties.

    Parameters
    ----------
    name : str
        Body name.
    segments : sequence
        :class:`Nose` (optional, first), then :class:`Cylinder` / :class:`Taper` from the nose
        backwards; at most one :class:`Fins` and any number of :class:`Insert`, anywhere.
    description : str
        Free text.
    provenance : dict, optional
        Item -> text (published or estimated, and the source).

    Returns
    -------
    Body

    Raises
    ------
    ValueError
        Naming the field, its value and what is allowed.
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"name = {name!r} is not allowed: must be a non-empty string")
    if isinstance(segments, (str, bytes)) or not isinstance(segments, Sequence) or not segments:
        raise ValueError(
            f"segments = {segments!r} is not allowed: must be a non-empty sequence of "
            "Nose, Cylinder, Taper, Fins, Insert"
        )
    for i, seg in enumerate(segments):
        if not isinstance(seg, (Nose, Cylinder, Taper, Fins, Insert)):
            raise ValueError(
                f"segments[{i}] = {seg!r} is not allowed: must be a Nose, Cylinder, Taper, "
                "Fins or Insert"
            )
    segments = tuple(segments)
    pieces, length = _hull_pieces(segments)

    fin_sets = [(i, seg) for i, seg in enumerate(segments) if isinstance(seg, Fins)]
    if len(fin_sets) > 1:
        raise ValueError(
            f"segments[{fin_sets[1][0]}] (Fins) is not allowed: at most one Fins set per body"
        )
    fins = fin_sets[0][1] if fin_sets else None
    if fins is not None and fins.trailing_edge_s > length * (1.0 + _RELATIVE_TOLERANCE):
        raise ValueError(
            f"Fins.leading_edge_s = {fins.leading_edge_s!r} m is not allowed with root_chord "
            f"{fins.root_chord!r} m: the fin must lie within the hull, leading_edge_s <= "
            f"{length - fins.root_chord!r} m (hull length {length!r} m)"
        )
    inserts = [(i, seg) for i, seg in enumerate(segments) if isinstance(seg, Insert)]
    for i, ins in inserts:
        _check_insert_inside(pieces, length, i, ins)

    # hull: mass and moments from exact quadrature
    s, r, w, rho = _quadrature(pieces, 0.0, length)
    dv = w * math.pi * r * r
    volume = float(dv.sum())
    volume_moment = float((dv * s).sum())
    mass = float((rho * dv).sum())
    mass_moment = float((rho * dv * s).sum())
    mass_second = float((rho * dv * s * s).sum())
    inertia_axial = float((rho * w * math.pi * r**4 / 2.0).sum())

    if fins is not None:
        fs, fr, fh, fw = _fin_quadrature(pieces, fins, 0.0, length)
        per_area = fins.count * fins.thickness  # fin volume per unit (single-fin) planform
        area = float((fw * fh).sum())
        fin_volume = per_area * area
        fin_mass = fins.density * fin_volume
        volume += fin_volume
        volume_moment += per_area * float((fw * fh * fs).sum())
        mass += fin_mass
        mass_moment += fins.density * per_area * float((fw * fh * fs).sum())
        mass_second += fins.density * per_area * float((fw * fh * fs * fs).sum())
        radial_second = float((fw * ((fr + fh) ** 3 - fr**3) / 3.0).sum())
        inertia_axial += (fins.density * per_area * radial_second
                          + fin_mass * fins.thickness**2 / 12.0)

    for _, ins in inserts:
        mass += ins.mass
        mass_moment += ins.mass * ins.s_center
        mass_second += ins.mass * (ins.s_center**2 + ins.length**2 / 12.0)
        inertia_axial += ins.mass * ins.radius**2 / 2.0

    s_cm = mass_moment / mass
    s_cv = volume_moment / volume
    inertia_transverse = mass_second - mass * s_cm**2 + inertia_axial / 2.0

    nose = segments[0] if isinstance(segments[0], Nose) else None
    r0 = float(_radius_at(pieces, length, 0.0))
    r_base = float(_radius_at(pieces, length, length))
    max_radius = max(max(p.radius(np.array(p.s_start)).item(), p.radius(np.array(p.s_end)).item())
                     for p in pieces)
    planform = fins.planform_area if fins else 0.0
    return Body(
        name=name,
        description=description,
        segments=segments,
        mass=mass,
        volume=volume,
        length=length,
        diameter=2.0 * max_radius,
        s_cm=s_cm,
        s_cv=s_cv,
        chi=s_cv - s_cm,
        inertia_axial=inertia_axial,
        inertia_transverse=inertia_transverse,
        nose_shape=nose.shape if nose else "flat",
        nose_length=nose.length if nose else 0.0,
        nose_radius=nose.radius if nose else r0,
        base_radius=r_base,
        front_face_area=math.pi * r0**2,
        base_area=math.pi * r_base**2,
        side_area=_side_area(pieces, 0.0, length),
        fin_count=fins.count if fins else 0,
        fin_span=fins.span if fins else 0.0,
        fin_root_chord=fins.root_chord if fins else 0.0,
        fin_tip_chord=fins.tip_chord if fins else 0.0,
        fin_thickness=fins.thickness if fins else 0.0,
        fin_planform_area=planform,
        fin_aspect_ratio=(2.0 * fins.span) ** 2 / (2.0 * planform) if fins else 0.0,
        provenance=dict(provenance or {}),
        _pieces=tuple(pieces),
        _fins=fins,
    )


def _check_insert_inside(pieces, length: float, index: int, ins: Insert) -> None:
    """Raise ValueError unless the insert lies inside the hull."""
    front, back = ins.s_center - ins.length / 2.0, ins.s_center + ins.length / 2.0
    tolerance = _RELATIVE_TOLERANCE * length
    if front < -tolerance or back > length + tolerance:
        raise ValueError(
            f"segments[{index}] (Insert).s_center = {ins.s_center!r} m is not allowed with "
            f"length {ins.length!r} m: the insert must lie within 0 <= s <= {length!r} m"
        )
    if ins.radius > 0:
        # profiles are linear or concave per piece: the smallest radius over [front, back]
        # is at an end or at a joint
        probes = [front, back] + [p.s_start for p in pieces if front < p.s_start < back]
        smallest = float(np.min(_radius_at(pieces, length, np.clip(probes, 0.0, length))))
        if ins.radius > smallest * (1.0 + _RELATIVE_TOLERANCE):
            raise ValueError(
                f"segments[{index}] (Insert).radius = {ins.radius!r} m is not allowed: must be "
                f"<= the hull radius {smallest!r} m over the insert's length"
            )
