"""Immersed fraction of body strips below a plane (strike_fmu.immersion) against quadrature.

A strip is a tilted circular cylinder; its cross-section at axial position eta is a disc whose
part below the plane is a circular segment (area fraction ``segment_fraction(x)``, x linear in
eta). The strip's immersed volume fraction is the mean of the segment fraction along the strip
and the immersed centroid its first moment; the module integrates both in closed form. Here
they are checked against adaptive quadrature (scipy.integrate.quad) of the segment fraction,
and the engine's one-pose path (:func:`strip_fractions_below`, closed form only for the strips
that cross the plane) against the array path (:func:`fraction_below`).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from strike_fmu.immersion import (fraction_below, highest_point, lowest_point,
                                  segment_fraction, strip_fractions_below)

N = 12
ETA_FRONT = np.linspace(1.2, -0.9, N)
ETA_BACK = ETA_FRONT - 2.1 / (N - 1)
RADIUS = np.linspace(0.05, 0.25, N)


def quadrature(z_plane, z_cm, axis_z, eta_front, eta_back, radius):
    """Fraction and moment (fraction × centroid position along the strip from its back, 1) of
    one strip by quadrature of the segment fraction."""
    half_height = radius * math.sqrt(max(1.0 - axis_z * axis_z, 0.0))

    def below(eta):
        z_axis = z_cm + eta * axis_z
        if half_height < 1e-12:
            return 1.0 if z_axis < z_plane else 0.0
        return float(segment_fraction((z_plane - z_axis) / half_height))

    length = eta_front - eta_back
    # break points where the segment fraction has kinks (x = ±1)
    points = [eta for eta in ((z_plane - z_cm - s * half_height) / axis_z for s in (-1, 1))
              if axis_z != 0.0 and eta_back < eta < eta_front]
    fraction = quad(below, eta_back, eta_front, points=points or None, epsabs=1e-13,
                    epsrel=1e-12)[0] / length
    moment = quad(lambda e: below(e) * (e - eta_back) / length, eta_back, eta_front,
                  points=points or None, epsabs=1e-13, epsrel=1e-12)[0] / length
    return fraction, moment


POSES = [(-0.8, 0.1), (-0.3, -0.2), (0.05, 0.0), (0.6, 0.4), (-0.999, 0.3), (0.2, 0.9)]


@pytest.mark.parametrize("axis_z, z_cm", POSES)
def test_fraction_and_centroid_match_quadrature(axis_z, z_cm):
    """Both paths against quadrature of the segment fraction, 1e-9 absolute."""
    reference = np.array([quadrature(0.0, z_cm, axis_z, ef, eb, r)
                          for ef, eb, r in zip(ETA_FRONT, ETA_BACK, RADIUS)])
    for fraction, moment in (fraction_below(0.0, z_cm, axis_z, ETA_FRONT, ETA_BACK, RADIUS),
                             strip_fractions_below(0.0, z_cm, axis_z, ETA_FRONT, ETA_BACK,
                                                   RADIUS)):
        np.testing.assert_allclose(fraction, reference[:, 0], atol=1e-9)
        np.testing.assert_allclose(moment, reference[:, 1], atol=1e-9)


def test_one_pose_path_equals_the_array_path():
    """Random poses, both paths: fractions equal to 1e-12; moments to 1e-9 where the axis is
    not near-horizontal (|axis_z| > 0.01) and 2e-6 where it is: there the array path's closed
    form loses digits to cancellation for a whole strip (spread of x just above
    SMALL_SPREAD), while the one-pose path classifies a wholly immersed strip exactly."""
    rng = np.random.default_rng(7)
    for _ in range(3000):
        axis_z = float(rng.uniform(-1.0, 1.0))
        z_cm = float(rng.uniform(-2.0, 2.0))
        a = fraction_below(0.0, z_cm, axis_z, ETA_FRONT, ETA_BACK, RADIUS)
        b = strip_fractions_below(0.0, z_cm, axis_z, ETA_FRONT, ETA_BACK, RADIUS)
        np.testing.assert_allclose(b[0], a[0], atol=1e-12)
        np.testing.assert_allclose(b[1], a[1], atol=1e-9 if abs(axis_z) > 0.01 else 2e-6)
    for axis_z in (-1.0, 1.0, 0.0, 1e-9):  # vertical and horizontal limits
        a = fraction_below(0.0, 0.3, axis_z, ETA_FRONT, ETA_BACK, RADIUS)
        b = strip_fractions_below(0.0, 0.3, axis_z, ETA_FRONT, ETA_BACK, RADIUS)
        np.testing.assert_allclose(b, a, atol=2e-6)


def test_many_crossing_strips_take_the_array_form():
    """A horizontal body lying across the plane: every strip crosses it (more than
    SCALAR_CROSSING_STRIPS), each half immersed when the axis lies in the plane."""
    fraction, moment = strip_fractions_below(0.0, 0.0, 0.0, ETA_FRONT, ETA_BACK, RADIUS)
    np.testing.assert_allclose(fraction, 0.5, atol=1e-12)
    np.testing.assert_allclose(moment, 0.25, atol=1e-12)


@pytest.mark.parametrize("extreme", [lowest_point, highest_point])
def test_lowest_and_highest_point_one_pose_equals_array(extreme):
    """The scalar paths of lowest_point and highest_point against their broadcasting path."""
    ends = np.concatenate([ETA_FRONT[:1], ETA_BACK])
    radii = np.concatenate([RADIUS[:1], RADIUS])
    axes = np.linspace(-1.0, 1.0, 41)
    many = extreme(np.full(axes.size, 0.7), axes, ends, radii)
    one = [extreme(0.7, float(a), ends, radii) for a in axes]
    np.testing.assert_allclose(one, many, rtol=0, atol=1e-15)
