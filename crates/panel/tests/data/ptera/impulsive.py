"""Ptera Software's lift of the impulsively started flat rectangular wing (README.md)."""
import sys, json
import pterasoftware as ps
from wing import wing_and_plane, solve

def run(span, chord=1.0, nc=8, ns=8, speed=10.0, alpha=5.0, chords=20):
    wing, plane = wing_and_plane(span, chord, nc, ns)
    op = ps.operating_point.OperatingPoint(vCg__E=speed, alpha=alpha)
    wcs = [ps.movements.wing_cross_section_movement.WingCrossSectionMovement(base_wing_cross_section=c)
           for c in wing.wing_cross_sections]
    wm = ps.movements.wing_movement.WingMovement(base_wing=wing, wing_cross_section_movements=wcs)
    dt = chord / (speed * nc)
    steps = int(round(chords * chord / (speed * dt)))
    cl, wall = solve(plane, wm, op, dt, steps)
    return cl, dt, wall

if __name__ == "__main__":
    span = float(sys.argv[1])
    cl, dt, wall = run(span)
    print(json.dumps({"span": span, "dt": dt, "wall_s": wall, "CL": cl}))
