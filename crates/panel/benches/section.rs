//! Section polars (`morph_panel::section`): the NACA 2412 at Re 10⁶, N_crit 9, 60 panels a side —
//! building the section (panels and the inverse of their system), one point at 4° started cold,
//! and a 30-point polar from −3° to 11.5° by 0.5°, swept from 0° up and down.

use criterion::{criterion_group, criterion_main, Criterion};
use morph_geometry::{Airfoil, Naca4};
use morph_panel::section::{Section, SectionOptions};
use std::hint::black_box;

fn section(c: &mut Criterion) {
    let airfoil = Airfoil::Naca4(Naca4::parse("2412").unwrap());
    let options = SectionOptions::at_reynolds(1e6);
    let mut group = c.benchmark_group("section_naca2412_re1e6");
    group.bench_function("build", |b| b.iter(|| Section::new(black_box(&airfoil), options).unwrap()));
    let s = Section::new(&airfoil, options).unwrap();
    group.bench_function("one_point_cold", |b| b.iter(|| s.point(black_box(4f64.to_radians()))));
    let alphas: Vec<f64> = (0..30).map(|k| (-3.0 + 0.5 * k as f64).to_radians()).collect();
    group.bench_function("polar_30_points", |b| b.iter(|| s.sweep(black_box(&alphas))));
    group.finish();
}

criterion_group!(benches, section);
criterion_main!(benches);
