#!/usr/bin/env python3
"""Window means of a revolving-wing run (revolving_wing.ini) and the
Dickinson et al. (1999) translational fit: shared by revolving_wing.sh and
mask_variants.sh.

Coefficients on the speed at the radius of gyration,
C = 2 F / (rho (Omega r2 R)^2 S); lift -Fz (stroke plane horizontal), drag
against the motion, right wing, averaged over phi in [-20, 60] deg (after
70 deg of travel, 1.9 cbar at r2; before the wings near each other at the
end of the stroke).
usage: revolving_coeffs.py HISTORY.csv FREQUENCY_HZ  ->  "CL CD"
"""
import csv
import math
import sys

RHO, R, S, R2 = 1.225, 3e-3, 3.2143e-6, 0.5432


def window(path, f):
    """Mean right-wing lift and drag coefficients over phi in [-20, 60] deg."""
    om = math.pi * f                    # 180 deg per period
    q = 0.5 * RHO * (om * R2 * R) ** 2 * S
    cl = cd = n = 0
    with open(path) as fh:
        for row in csv.DictReader(fh):
            phi = float(row["right_phi_deg"])
            if -20.0 <= phi <= 60.0:
                p = math.radians(phi)
                fx, fy, fz = (float(row["right_F%s_N" % c]) for c in "xyz")
                cl += -fz / q
                cd += -(fx * math.cos(p) - fy * math.sin(p)) / q
                n += 1
    return cl / n, cd / n


def fit(alpha_deg):
    """Dickinson et al. (1999) translational C_L, C_D at alpha."""
    a = math.radians(alpha_deg)
    return (0.225 + 1.58 * math.sin(2.13 * a - math.radians(7.20)),
            1.92 - 1.55 * math.cos(2.04 * a - math.radians(9.82)))


if __name__ == "__main__":
    cl, cd = window(sys.argv[1], float(sys.argv[2]))
    print("%.5f %.5f" % (cl, cd))
