"""The flat rectangular wing both reference runs use, and Ptera's unsteady solve of a movement."""
import time
import pterasoftware as ps


def wing_and_plane(span, chord, nc, ns):
    """Ptera's symmetric wing of uniform `nc` x `ns`-per-half panels (NACA 0012's camber line, flat)."""
    af = ps.geometry.airfoil.Airfoil(name="naca0012")
    root = ps.geometry.wing_cross_section.WingCrossSection(airfoil=af, num_spanwise_panels=ns, chord=chord,
        Lp_Wcsp_Lpp=(0.0, 0.0, 0.0), spanwise_spacing="uniform", control_surface_symmetry_type="symmetric")
    tip = ps.geometry.wing_cross_section.WingCrossSection(airfoil=af, num_spanwise_panels=None, chord=chord,
        Lp_Wcsp_Lpp=(0.0, span / 2, 0.0), control_surface_symmetry_type="symmetric")
    wing = ps.geometry.wing.Wing(wing_cross_sections=[root, tip], symmetric=True, symmetryNormal_G=(0.0, 1.0, 0.0),
        symmetryPoint_G_Cg=(0.0, 0.0, 0.0), num_chordwise_panels=nc, chordwise_spacing="uniform")
    plane = ps.geometry.airplane.Airplane(wings=[wing], s_ref=span * chord, c_ref=chord, b_ref=span)
    return wing, plane


def solve(plane, wing_movement, op, dt, steps):
    """Each step's lift coefficient with a prescribed wake, and the solver's wall time, s."""
    am = ps.movements.airplane_movement.AirplaneMovement(base_airplane=plane, wing_movements=[wing_movement])
    om = ps.movements.operating_point_movement.OperatingPointMovement(base_operating_point=op)
    mv = ps.movements.movement.Movement(airplane_movements=[am], operating_point_movement=om, delta_time=dt,
        num_steps=steps)
    problem = ps.problems.UnsteadyProblem(movement=mv, only_final_results=False)
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(unsteady_problem=problem)
    t0 = time.time()
    solver.run(prescribed_wake=True)
    wall = time.time() - t0
    cl = []
    for sp in problem.steady_problems:
        c = sp.airplanes[0].forceCoefficients_W
        cl.append(float(-c[2]) if c is not None else float('nan'))
    return cl, wall
