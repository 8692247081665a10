"""Ptera Software's lift of a flat rectangular wing pitching about its quarter chord (the unsteady
lattice's pitching case): AR 5, chord 1 m, 8 x 16 uniform rings, 5 deg mean angle, 1 deg
amplitude, 10 m/s, a step of a panel's crossing, three periods, prescribed wake (README.md)."""
import sys, json, math
import pterasoftware as ps
from wing import wing_and_plane, solve

def run(k, span=5.0, chord=1.0, nc=8, ns=8, speed=10.0, alpha=5.0, amplitude=1.0, periods=3):
    wing, plane = wing_and_plane(span, chord, nc, ns)
    op = ps.operating_point.OperatingPoint(vCg__E=speed, alpha=alpha)
    period = math.pi * chord / (k * speed)
    wcs = [ps.movements.wing_cross_section_movement.WingCrossSectionMovement(base_wing_cross_section=c)
           for c in wing.wing_cross_sections]
    wm = ps.movements.wing_movement.WingMovement(base_wing=wing, wing_cross_section_movements=wcs,
        ampAngles_Gs_to_Wn_ixyz=(0.0, amplitude, 0.0), periodAngles_Gs_to_Wn_ixyz=(0.0, period, 0.0),
        rotationPointOffset_Gs_Ler=(0.25 * chord, 0.0, 0.0))
    dt = chord / (speed * nc)
    steps = int(round(periods * period / dt))
    cl, wall = solve(plane, wm, op, dt, steps)
    return cl, dt, period, wall

if __name__ == "__main__":
    k = float(sys.argv[1])
    cl, dt, period, wall = run(k)
    print(json.dumps({"k": k, "dt": dt, "period": period, "wall_s": wall, "CL": cl}))
