"""Ptera Software's lift of a flat rectangular wing pitching about its quarter chord (the unsteady
lattice's pitching case): AR 5, chord 1 m, 8 x 16 uniform rings, 5 deg mean angle, 1 deg
amplitude, 10 m/s, a step of a panel's crossing, three periods, prescribed wake."""
import sys, time, json, math
import pterasoftware as ps

def run(k, span=5.0, chord=1.0, nc=8, ns=8, speed=10.0, alpha=5.0, amplitude=1.0, periods=3):
    af = ps.geometry.airfoil.Airfoil(name="naca0012")
    root = ps.geometry.wing_cross_section.WingCrossSection(airfoil=af, num_spanwise_panels=ns, chord=chord,
        Lp_Wcsp_Lpp=(0.0, 0.0, 0.0), spanwise_spacing="uniform", control_surface_symmetry_type="symmetric")
    tip = ps.geometry.wing_cross_section.WingCrossSection(airfoil=af, num_spanwise_panels=None, chord=chord,
        Lp_Wcsp_Lpp=(0.0, span / 2, 0.0), control_surface_symmetry_type="symmetric")
    wing = ps.geometry.wing.Wing(wing_cross_sections=[root, tip], symmetric=True, symmetryNormal_G=(0.0, 1.0, 0.0),
        symmetryPoint_G_Cg=(0.0, 0.0, 0.0), num_chordwise_panels=nc, chordwise_spacing="uniform")
    plane = ps.geometry.airplane.Airplane(wings=[wing], s_ref=span * chord, c_ref=chord, b_ref=span)
    op = ps.operating_point.OperatingPoint(vCg__E=speed, alpha=alpha)
    period = math.pi * chord / (k * speed)
    wcs = [ps.movements.wing_cross_section_movement.WingCrossSectionMovement(base_wing_cross_section=c)
           for c in wing.wing_cross_sections]
    wm = ps.movements.wing_movement.WingMovement(base_wing=wing, wing_cross_section_movements=wcs,
        ampAngles_Gs_to_Wn_ixyz=(0.0, amplitude, 0.0), periodAngles_Gs_to_Wn_ixyz=(0.0, period, 0.0),
        rotationPointOffset_Gs_Ler=(0.25 * chord, 0.0, 0.0))
    am = ps.movements.airplane_movement.AirplaneMovement(base_airplane=plane, wing_movements=[wm])
    om = ps.movements.operating_point_movement.OperatingPointMovement(base_operating_point=op)
    dt = chord / (speed * nc)
    steps = int(round(periods * period / dt))
    mv = ps.movements.movement.Movement(airplane_movements=[am], operating_point_movement=om, delta_time=dt,
        num_steps=steps)
    problem = ps.problems.UnsteadyProblem(movement=mv, only_final_results=False)
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(unsteady_problem=problem)
    t0 = time.time()
    solver.run(prescribed_wake=True)
    wall = time.time() - t0
    cl = [float(-sp.airplanes[0].forceCoefficients_W[2]) for sp in problem.steady_problems]
    return cl, dt, period, wall

if __name__ == "__main__":
    k = float(sys.argv[1])
    cl, dt, period, wall = run(k)
    print(json.dumps({"k": k, "dt": dt, "period": period, "wall_s": wall, "CL": cl}))
