//! The extremum-seeking kinds through the simulator, what a user of `formation run`
//! gets: agent-steps per second of a ring of 100 seeking unicycles beside the attitude
//! ring of 100 (the adaptive optimal-norm law (3.67)+(3.73)) measured in the same run,
//! and the motion-camouflage scenario of Fig. 4.19–4.21 run for 2000 s at its step
//! (0.01 s: 200 000 steps of chaser and evader, messages exchanged every step; target
//! < 1 s). The observer samples twice per run.
//!
//! Run: `cargo bench -p formation-benches --bench seeking_sim`.

#![allow(missing_docs, clippy::unwrap_used)] // criterion_group! generates undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use formation_sim::runner::NoHooks;
use formation_sim::scenario::bundled;
use formation_sim::{Runner, Scenario};

const RING: u32 = 100;
const STEPS: u64 = 1000;

/// 100 unicycles on a ring of radius 5 m around the source of Section 4.5, seeking it
/// together with the distance formation of Fig. 4.12 (the law of the bundled
/// scenarios, its field read at every stage).
fn unicycle_ring() -> Scenario {
    let points: Vec<String> = (0..RING)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * f64::from(i) / f64::from(RING);
            format!("[{}, {}]", 5.0 * a.cos(), 5.0 * a.sin())
        })
        .collect();
    let headings: Vec<String> = (0..RING)
        .map(|i| {
            format!(
                "{}",
                2.0 * std::f64::consts::PI * f64::from(i) / f64::from(RING) + 1.5
            )
        })
        .collect();
    let text = format!(
        r#"name = "bench"
duration = {duration}
step = 0.002
[agents]
kind = "unicycle_seeker"
count = {RING}
speed = 0.1
position = {{ kind = "given", values = [{points}] }}
heading = {{ kind = "given", values = [{headings}] }}
[field]
kind = "quadratic"
value = 1.0
centre = [1.0, 1.0]
hessian = [[-2.0, 0.0], [0.0, -2.4]]
[graph]
kind = "ring"
[law]
kind = "source_seeking"
amplitude = 1.0
frequency = 60.0
steering = 20.0
sensor_offset = 0.1
filter = {{ kind = "high_pass", cutoff = 1.0 }}
formation = {{ kind = "distance", weight = 5.0, distance = 1.0 }}
[record]
every = {STEPS}
"#,
        duration = STEPS as f64 * 0.002,
        points = points.join(", "),
        headings = headings.join(", "),
    );
    Scenario::from_toml(&text).unwrap()
}

fn attitude_ring() -> Scenario {
    let text = format!(
        r#"name = "bench"
seed = 1
duration = {duration}
step = 0.001
[agents]
kind = "rigid_body"
count = {RING}
inertia = {{ kind = "uniform", min = 0.5, max = 1.5 }}
attitude = {{ kind = "random_angle", max_angle = 2.5 }}
[graph]
kind = "ring"
[law]
kind = "optimal_norm_adaptive"
mu = 5.0
alpha = 1.0
[record]
every = {STEPS}
[observer]
lyapunov = false
"#,
        duration = STEPS as f64 * 0.001,
    );
    Scenario::from_toml(&text).unwrap()
}

fn networks(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim_ring_100_agent_steps_f64");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    g.throughput(Throughput::Elements(u64::from(RING) * STEPS));
    for (name, scenario) in [
        ("unicycle_source_seeking", unicycle_ring()),
        ("attitude_optimal_norm_adaptive", attitude_ring()),
    ] {
        let runner = Runner::new(scenario).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| black_box(runner.run(&mut NoHooks).unwrap()))
        });
    }
    g.finish();
}

fn camouflage(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim_camouflage_2000s_f64");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(8));
    // The scenario ends at capture (≈ 700 s); a capture radius no run reaches keeps
    // the pair going for the whole 2000 s.
    let text = bundled("fig4_19_camouflage_seeking")
        .unwrap()
        .replace("capture_radius = 0.05", "capture_radius = 1e-12");
    let mut s = Scenario::from_toml(&text).unwrap();
    s.duration = 2000.0;
    s.record.every = s.steps();
    let runner = Runner::new(s).unwrap();
    assert_eq!(runner.run(&mut NoHooks).unwrap().steps, 200_000);
    g.bench_function("fig4_19_seeking", |b| {
        b.iter(|| black_box(runner.run(&mut NoHooks).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, networks, camouflage);
criterion_main!(benches);
