"""
Unit conversions, in one place: the paper states its thresholds in cm and degrees.

Everything in FGNP is SI (m, rad, s); configs that quote the paper multiply by these.
"""

import math

CM = 0.01  # m per centimetre
DEG = math.pi / 180.0  # rad per degree


def cm_to_m(value):
    """Convert a length from cm (the paper's unit) to m."""
    return value * CM


def deg_to_rad(value):
    """Convert an angle from degrees to rad."""
    return value * DEG
