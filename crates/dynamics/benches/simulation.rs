//! A 200 s run of the default aircraft at 100 Hz (fixed-step RK4, 20 000 steps, 80 000 evaluations of
//! the six-degree-of-freedom model with table aerodynamics and moving parts), span morphing from
//! t = 11 s over 9 s: the thesis's open-loop study case; and, as the reference the run is measured
//! against, single evaluations of the model mid-morph and at rest.

use criterion::{criterion_group, criterion_main, Criterion};
use morph_dynamics_core::aero::Controls;
use morph_dynamics_core::aircraft::State;
use morph_dynamics_core::integrate::rk4;
use morph_dynamics_core::mav::{ThesisMav, CRUISE_ALTITUDE, CRUISE_SPEED};
use morph_dynamics_core::morph::Morphing;
use morph_dynamics_core::schedule::Schedule;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let morphing = Morphing::from([Schedule::constant(0.0).unwrap(), Schedule::ramp(0.0, 1.0, 11.0, 20.0).unwrap()]);
    let aircraft = ThesisMav::default().aircraft(morphing).unwrap();
    let controls = Controls { elevator: 0.0, throttle: 0.3, ..Controls::default() };
    let mut x0 = State::zeros();
    x0[0] = CRUISE_SPEED;
    x0[2] = 0.6;
    x0[7] = 0.033;
    x0[11] = -CRUISE_ALTITUDE;
    let mut group = c.benchmark_group("simulation");
    group.sample_size(10);
    group.bench_function("thesis_mav_200s_100Hz_rk4", |b| {
        b.iter(|| black_box(rk4(|t, x| aircraft.derivative(t, x, &controls), 0.0, x0, 200.0, 0.01, 10).unwrap()))
    });
    // One evaluation at a new time for every call: mid-morph (the mass state computed afresh) and
    // after the morph (the mass state from the at-rest memo).
    for (name, start) in [("one_derivative_mid_morph", 15.0), ("one_derivative_at_rest", 100.0)] {
        let mut t = start;
        group.bench_function(name, |b| {
            b.iter(|| {
                t += 1e-9;
                black_box(aircraft.derivative(black_box(t), black_box(&x0), &controls).unwrap())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
