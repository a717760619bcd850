"""Strip loads of a body in a fluid (air or water): drag, lift (normal force), fins, roll damping.

Pure functions; the air and water media call :func:`fluid_strip_forces` with their own density
and viscosity. Per strip (see physics brief §3):

- viscous cross-flow drag ½ ρ η C_d⊥(Re_d) (2 r dη) |u_⊥| u_⊥ (Allen & Perkins 1951): the body's
  lift and normal force away from small attack angles, and its pitch/yaw damping;
- axial pressure drag on the rings of the profile that face the motion, with a local-slope
  (cone) drag coefficient, flat faces as blunt faces, and base drag on the rings facing away;
- skin friction (ITTC-1957 line) on the lateral surface;
- the separated-base correction of slender-body theory (Allen & Perkins 1951, NACA TR 1048): the
  cross-flow momentum ρ S_b u⊥ that a blunt base sheds into the wake, a force −ρ |u_a| S_b u⊥ at
  the base, which reduces the Munk moment by ρ U² α S_b (L − x_cm) as in their formula;
- fins: normal force of the fin–body combination by slender-body theory (with Helmbold's
  aspect-ratio correction) at small attack angle, growing into flat-plate cross-flow drag at
  large angle; roll damping from the fins and from hull skin friction.

The added mass and the Munk moment are not here: the engine computes them from the medium
density (Kirchhoff equations), as they belong to the body-fluid inertia.
"""

from __future__ import annotations

import math

import numpy as np

from strike_fmu.coefficients import Coefficient, CoefficientTable
from strike_fmu.media import lever_preserving_weights

FLUID_LOAD_COEFFICIENTS = CoefficientTable(
    "Fluid strip-load coefficients",
    (
        Coefficient(
            "crossflow_cd_log10_re", (2.0, 3.0, 4.0, 5.0, 5.3, 5.5, 5.7, 6.0, 6.54, 7.0, 8.0),
            "1", "Roshko 1961, JFM 10:345 (Fig. 2); Hoerner 1965, Fluid-Dynamic Drag, ch. 3",
            "published", "log10 of the cross-flow Reynolds number ρ|u⊥|d/μ (table abscissa)"),
        Coefficient(
            "crossflow_cd", (1.30, 1.00, 1.15, 1.20, 1.10, 0.40, 0.30, 0.30, 0.70, 0.70, 0.70),
            "1", "Roshko 1961, JFM 10:345 (Fig. 2); Hoerner 1965, Fluid-Dynamic Drag, ch. 3",
            "published",
            "circular cylinder in cross-flow: subcritical ≈1.2, drag crisis to ≈0.3 near "
            "Re = 5e5–1e6, recovering to 0.7 above 3.5e6 (values read off the published curves)"),
        Coefficient(
            "crossflow_efficiency_fineness", (1.0, 2.0, 5.0, 10.0, 20.0, 40.0, 1.0e3),
            "1", "Hoerner 1965, Fluid-Dynamic Drag, ch. 3 (finite-length factor); "
            "Allen & Perkins 1951, NACA TR 1048", "textbook",
            "fineness ratio L/d (table abscissa)"),
        Coefficient(
            "crossflow_efficiency", (0.55, 0.58, 0.62, 0.68, 0.76, 0.82, 1.00),
            "1", "Hoerner 1965, Fluid-Dynamic Drag, ch. 3 (finite-length factor); "
            "Allen & Perkins 1951, NACA TR 1048", "textbook",
            "ratio of a finite cylinder's cross-flow drag to the infinite cylinder's"),
        Coefficient(
            "cone_apex_deg", (0.0, 20.0, 30.0, 40.0, 60.0, 90.0, 120.0, 180.0),
            "deg", "Hoerner 1965, Fluid-Dynamic Drag, ch. 3 (cones in axial flow)", "textbook",
            "full apex angle of a cone (table abscissa); a profile ring uses its local slope"),
        Coefficient(
            "cone_cd", (0.05, 0.10, 0.15, 0.20, 0.30, 0.50, 0.80, 1.17),
            "1", "Hoerner 1965, Fluid-Dynamic Drag, ch. 3 (cones in axial flow)", "textbook",
            "drag coefficient on the frontal area, fully wetted flow"),
        Coefficient(
            "flat_face_cd", 0.80, "1",
            "Hoerner 1965, Fluid-Dynamic Drag, ch. 3: blunt (flat-faced) cylinder in axial flow, "
            "forebody drag ≈ 0.8 (total ≈ 0.82 for L/d 2–4 including base)", "textbook"),
        Coefficient(
            "base_drag_factor", 0.029, "1",
            "Hoerner 1965, Fluid-Dynamic Drag, ch. 3: base drag C_DB = 0.029/sqrt(C_D,forebody) "
            "(both on base area), subsonic", "textbook"),
        Coefficient(
            "ittc_numerator", 0.075, "1", "ITTC 1957 model-ship correlation line, "
            "C_f = 0.075/(log10 Re − 2)^2", "textbook"),
        Coefficient(
            "ittc_min_reynolds", 1.0e5, "1",
            "ITTC 1957 line validity: applied no lower than Re = 1e5 (laminar-transitional below)",
            "estimated", "keeps C_f bounded (≈ 0.0083) at low speed, where friction is negligible"),
        Coefficient(
            "fin_plate_cd", 1.17, "1",
            "Hoerner 1965, Fluid-Dynamic Drag, ch. 3: flat plate normal to the flow, low aspect ratio",
            "textbook", "fin normal-force coefficient at 90° attack"),
    ),
)

_T = FLUID_LOAD_COEFFICIENTS
_LOG_RE = np.asarray(_T.value("crossflow_cd_log10_re"))
_CD_RE = np.asarray(_T.value("crossflow_cd"))
_APEX = np.radians(np.asarray(_T.value("cone_apex_deg")))
_CONE_CD = np.asarray(_T.value("cone_cd"))


def crossflow_drag_coefficient(reynolds):
    """Cross-flow drag coefficient (1) of a circular cylinder at Reynolds number ``reynolds`` (1).

    Piecewise-linear in log10(Re) through the table ``crossflow_cd`` (Roshko 1961; Hoerner 1965):
    subcritical ≈ 1.2, drag crisis to ≈ 0.3, supercritical recovery to 0.7 above Re ≈ 3.5e6.
    """
    if not isinstance(reynolds, np.ndarray):
        reynolds = np.asarray(reynolds, dtype=float)
    return np.interp(np.log10(reynolds + 1.0), _LOG_RE, _CD_RE)


def crossflow_efficiency(fineness: float) -> float:
    """Finite-length factor η (1) on the cross-flow drag of a body of fineness L/d (1)."""
    return float(np.interp(fineness, _T.value("crossflow_efficiency_fineness"),
                           _T.value("crossflow_efficiency")))


def cone_drag_coefficient(apex_angle):
    """Axial drag coefficient (1) of a cone of full apex angle ``apex_angle`` (rad), Hoerner."""
    return np.interp(apex_angle, _APEX, _CONE_CD)


_ITTC_NUMERATOR = _T.value("ittc_numerator")
_ITTC_MIN_RE = _T.value("ittc_min_reynolds")


def skin_friction_coefficient(reynolds: float) -> float:
    """Turbulent skin-friction coefficient (1), ITTC-1957 line, at length Reynolds number (1)."""
    re = max(float(reynolds), _ITTC_MIN_RE)
    return _ITTC_NUMERATOR / (math.log10(re) - 2.0) ** 2


def helmbold_lift_slope(aspect_ratio: float) -> float:
    """Lift-curve slope (1/rad) of a low-aspect-ratio wing, Helmbold (1942) equation.

    C_Lα = 2π A / (2 + sqrt(A² + 4)); A = aspect ratio (1). Anderson, *Fundamentals of
    Aerodynamics*, §5.3. Tends to π A / 2 (slender-wing theory) for small A.
    """
    if aspect_ratio <= 0.0:
        return 0.0
    return 2.0 * math.pi * aspect_ratio / (2.0 + math.sqrt(aspect_ratio**2 + 4.0))


def fin_body_normal_force_area(tip_radius: float, body_radius: float, aspect_ratio: float) -> float:
    """Normal-force slope × area (m²/rad) that cruciform fins add to a body, slender-body theory.

    Slender-body theory for a wing–body combination (Pitts, Nielsen & Kaattari 1957, NACA TR
    1307; Nielsen, *Missile Aerodynamics*, 1960, ch. 5): fins of semi-span (tip radius)
    ``s`` on a body of radius ``a`` add ``2π (s² − a²)² / s²`` to dN/d(qα), including the lift
    carried over onto the body. Scaled by Helmbold's lift slope over the slender-wing slope
    π A / 2 (≤ 1) for the fins' finite aspect ratio ``A`` (1).

    Parameters
    ----------
    tip_radius : float
        Distance from the body axis to the fin tips (m).
    body_radius : float
        Hull radius at the fins (m).
    aspect_ratio : float
        Aspect ratio of two opposite exposed fins (1).
    """
    s, a = tip_radius, body_radius
    if s <= a or aspect_ratio <= 0.0:
        return 0.0
    slender = 0.5 * math.pi * aspect_ratio
    return 2.0 * math.pi * (s * s - a * a) ** 2 / (s * s) * min(1.0, helmbold_lift_slope(aspect_ratio) / slender)


def ring_drag_coefficients(strips, nose_shape: str, flat_nose: bool, flat_base: bool):
    """Axial drag coefficients (1) of each strip's forward- and aft-facing rings.

    A ring's coefficient is that of a cone with the ring's local profile slope (Hoerner's cone
    table), so an ogive, a cone and a boat-tail each get their own; flat faces (a flat nose, a
    flat base met tail-first) are blunt faces.

    Returns
    -------
    cd_fwd, cd_aft : ndarray
        Coefficients on ``strips.frontal_area_fwd`` (used when moving nose-first) and
        ``strips.frontal_area_aft`` (used when moving tail-first).
    """
    dr = np.abs(strips.radius_back - strips.radius_front)
    half_angle = np.arctan2(dr, strips.length)
    cd_slope = cone_drag_coefficient(2.0 * half_angle)
    cd_flat = _T.value("flat_face_cd")
    cd_fwd = cd_slope.copy()
    cd_aft = cd_slope.copy()
    face_nose = np.pi * strips.radius_front[0] ** 2 if flat_nose else 0.0
    if flat_nose and strips.frontal_area_fwd[0] > 0:
        ring = strips.frontal_area_fwd[0] - face_nose
        cd_fwd[0] = (cd_flat * face_nose + cd_slope[0] * ring) / strips.frontal_area_fwd[0]
    face_base = np.pi * strips.radius_back[-1] ** 2 if flat_base else 0.0
    if flat_base and strips.frontal_area_aft[-1] > 0:
        ring = strips.frontal_area_aft[-1] - face_base
        cd_aft[-1] = (cd_flat * face_base + cd_slope[-1] * ring) / strips.frontal_area_aft[-1]
    return cd_fwd, cd_aft


def base_drag_coefficient(forebody_cd: float) -> float:
    """Base drag coefficient (1, on base area) from the forebody drag coefficient, Hoerner."""
    return _T.value("base_drag_factor") / math.sqrt(max(forebody_cd, 1e-3))


class FluidLoadModel:
    """Body-dependent arrays for :meth:`forces`, precomputed once per run (not in the hot loop).

    Parameters
    ----------
    body : strike_fmu.body.Body
    strips : strike_fmu.body.Strips
    """

    def __init__(self, body, strips):
        self.strips = strips
        flat_nose = body.nose_shape == "flat"
        flat_base = body.base_radius > 0.0
        self.cd_fwd, self.cd_aft = ring_drag_coefficients(strips, body.nose_shape, flat_nose, flat_base)
        nose_area = float(np.sum(strips.frontal_area_fwd))
        forebody_cd = float(np.sum(self.cd_fwd * strips.frontal_area_fwd)) / nose_area if nose_area else 1.0
        tail_area = float(np.sum(strips.frontal_area_aft))
        tail_cd = float(np.sum(self.cd_aft * strips.frontal_area_aft)) / tail_area if tail_area else 1.0
        self.base_cd_fwd = base_drag_coefficient(forebody_cd)  # on aft rings when nose-first
        self.base_cd_aft = base_drag_coefficient(tail_cd)       # on fore rings when tail-first
        # pressure-drag area × coefficient when moving nose-first / tail-first
        self.cda_nose_first = self.cd_fwd * strips.frontal_area_fwd + self.base_cd_fwd * strips.frontal_area_aft
        self.cda_tail_first = self.cd_aft * strips.frontal_area_aft + self.base_cd_aft * strips.frontal_area_fwd
        eta_cf = crossflow_efficiency(body.length / body.diameter)
        centroids = strips.centroid_eta
        # cross-flow drag at each strip's projected-area centroid, moved onto the centroids
        self.crossflow_area = lever_preserving_weights(strips.projected_centroid_eta, centroids) \
            @ (eta_cf * 2.0 * strips.radius * strips.length)
        self.diameter = 2.0 * strips.radius
        self.side_area = strips.side_area
        self.length = body.length
        # fins: effective planform of one fin pair per strip (half of all fins, for 3+ fins)
        fin_count = getattr(body, "fin_count", 0) or 0
        self.has_fins = fin_count > 0 and float(np.sum(strips.fin_area)) > 0.0
        # n ≥ 3 equally spaced fins: normal force of n/2 fins in the cross-flow plane; a single
        # pair averaged over roll gives the same, so half of all fins' planform in every case.
        self.fin_pair_area = 0.5 * strips.fin_area
        self.fin_lift_slope = helmbold_lift_slope(body.fin_aspect_ratio) if self.has_fins else 0.0
        self.fin_plate_cd = _T.value("fin_plate_cd")
        if self.has_fins:
            weights = strips.fin_area / float(np.sum(strips.fin_area))
            hull_at_fins = float(np.dot(weights, strips.radius))
            total = fin_body_normal_force_area(hull_at_fins + body.fin_span, hull_at_fins,
                                               body.fin_aspect_ratio)
            # each strip's fin load at the strip's fin-planform centroid
            to_centroids = lever_preserving_weights(strips.fin_centroid_eta, centroids)
            self.fin_normal_area = to_centroids @ (total * weights)
            self.fin_pair_area = to_centroids @ self.fin_pair_area
        else:
            self.fin_normal_area = np.zeros(strips.n)
        fin_arm = strips.radius + 0.5 * (body.fin_span if self.has_fins else 0.0)
        # roll damping: each fin's normal force at its mid-span radius times that radius
        self.fin_roll_area_arm2 = strips.fin_area * fin_arm**2
        self.hull_roll_area_r3 = strips.side_area * strips.radius**3
        # separated base (Allen & Perkins 1951): the cross-flow momentum ρ S_b u⊥ carried past a
        # blunt base is lost to the wake, a force -ρ |u_a| S_b u⊥ at the base (nose-first) or at a
        # flat nose face (tail-first)
        self.base_area_nose_first = np.zeros(strips.n)
        self.base_area_tail_first = np.zeros(strips.n)
        if flat_base:
            self.base_area_nose_first[-1] = np.pi * strips.radius_back[-1] ** 2
        if flat_nose:
            self.base_area_tail_first[0] = np.pi * strips.radius_front[0] ** 2
        # the separated faces' loads at the faces themselves (base: the tail end; nose face: the
        # nose end), moved onto the centroids of the end strips
        ends = lever_preserving_weights((strips.eta_back[-1], strips.eta_front[0]), centroids)
        self.base_area_nose_first = ends[:, 0] * self.base_area_nose_first[-1]
        self.base_area_tail_first = ends[:, 1] * self.base_area_tail_first[0]
        self.fin_pair_plate_area = self.fin_pair_area * self.fin_plate_cd

    def forces(self, k, rho, mu, fraction=None, axial_factor=1.0, fin_factor=1.0):
        """Strip forces (N, body axes, shape (n, 3)) and roll moment (N·m).

        Parameters
        ----------
        k : strike_fmu.media.StripKinematics
        rho : ndarray or float
            Fluid density (kg/m³) at each strip.
        mu : float
            Dynamic viscosity (Pa·s).
        fraction : ndarray, optional
            Weights (1) replacing ``k.fraction`` (e.g. immersed × wetted fraction in a cavity).
        axial_factor, fin_factor : float
            Multipliers (1) of the axial drag and of the fin normal-force slope (compressibility
            in air, :mod:`media_plugins.compressible`).
        """
        f = k.fraction if fraction is None else fraction
        ua = k.axial_velocity
        abs_ua = abs(ua)
        sn = k.speed_normal
        half_rho_f = 0.5 * rho * f
        # cross-flow drag (Re-dependent), opposing the strip's cross-flow velocity; with fins,
        # their flat-plate cross-flow drag and their slender-body normal force
        cdn = crossflow_drag_coefficient(sn * (rho / mu * self.diameter))
        if self.has_fins:
            normal_area = cdn * self.crossflow_area
            normal_area += self.fin_pair_plate_area
            normal_area *= sn
            normal_area += self.fin_normal_area * (abs_ua * fin_factor)
        else:
            normal_area = cdn * self.crossflow_area * sn
        normal_coeff = half_rho_f * normal_area
        # axial pressure drag, skin friction and base separation, by direction of motion
        nose_first = ua >= 0.0
        cda = self.cda_nose_first if nose_first else self.cda_tail_first
        speed_body = k.max_speed
        rho_ref = rho if isinstance(rho, float) else float(np.max(rho))
        cf = skin_friction_coefficient(rho_ref * speed_body * self.length / mu)
        axial = half_rho_f * (cda + cf * self.side_area)
        axial *= -abs_ua * ua * axial_factor
        # the separated base: one face (the base nose-first, a flat nose tail-first)
        base = self.base_area_nose_first if nose_first else self.base_area_tail_first
        normal_coeff += (2.0 * abs_ua) * half_rho_f * base
        p = k.omega[0]
        roll = -float(half_rho_f @ self.hull_roll_area_r3) * cf * abs(p) * p
        if self.has_fins:
            roll -= float(half_rho_f @ self.fin_roll_area_arm2) * self.fin_lift_slope * abs_ua * p
        forces = k.u_normal * -normal_coeff[:, None]
        forces[:, 0] = axial
        return forces, roll
