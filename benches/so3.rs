//! Kernels of the SO(3) core: hat, vee, exp, log, quaternion extraction and the two
//! error functions, in f32 and f64. Inputs are fixed (seeded by construction) and
//! passed through `black_box`.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error, trace_error};
use formation_so3::integrator::exp_step;
use formation_so3::nalgebra::Vector3;
use formation_so3::{Real, SO3, hat, vee};

fn kernels<T: Real>(c: &mut Criterion, ty: &str) {
    let lit = T::lit;
    let w = Vector3::new(lit(0.3), lit(-1.1), lit(2.2));
    let near_pi =
        Vector3::new(lit(1.0), lit(2.0), lit(-2.0)) * lit((core::f64::consts::PI - 1e-6) / 3.0);
    let r_i = SO3::exp(&Vector3::new(lit(-0.4), lit(0.2), lit(0.9)));
    let r_j = SO3::exp(&w);
    let r_pi = SO3::exp(&near_pi);
    let (om_i, om_j) = (
        Vector3::new(lit(0.1), lit(0.2), lit(-0.3)),
        Vector3::new(lit(-0.2), lit(0.0), lit(0.4)),
    );
    let k = hat(&w);

    let mut g = c.benchmark_group(format!("so3_{ty}"));
    g.bench_function("hat", |b| b.iter(|| hat(black_box(&w))));
    g.bench_function("vee", |b| b.iter(|| vee(black_box(&k))));
    g.bench_function("exp", |b| b.iter(|| SO3::exp(black_box(&w))));
    g.bench_function("exp_near_pi", |b| b.iter(|| SO3::exp(black_box(&near_pi))));
    g.bench_function("log", |b| b.iter(|| black_box(&r_j).log()));
    g.bench_function("log_near_pi", |b| b.iter(|| black_box(&r_pi).log()));
    g.bench_function("quaternion", |b| b.iter(|| black_box(&r_j).quaternion()));
    g.bench_function("trace_error", |b| {
        b.iter(|| {
            trace_error(
                black_box(&r_i),
                black_box(&r_j),
                black_box(&om_i),
                black_box(&om_j),
            )
        });
    });
    g.bench_function("half_angle_error", |b| {
        b.iter(|| {
            half_angle_error(
                black_box(&r_i),
                black_box(&r_j),
                black_box(&om_i),
                black_box(&om_j),
                AntipodalPolicy::Printed,
            )
        });
    });
    g.bench_function("exp_step", |b| {
        b.iter(|| exp_step(black_box(&r_i), black_box(&w), lit(1e-3)))
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    kernels::<f32>(c, "f32");
    kernels::<f64>(c, "f64");
}

criterion_group!(benches, bench);
criterion_main!(benches);
