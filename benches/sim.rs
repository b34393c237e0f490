//! Full runs of the simulator, as agent-steps per second: the 13-agent tree of
//! Fig. 3.10a and rings of 10², 10³, 10⁴ agents, single-threaded, RK4 (RKMK4), the
//! adaptive optimal-norm law (3.67)+(3.73) in f64. Work per step is linear in agents +
//! edges, so the rate should stay flat across the rings. Seeded scenarios; the observer
//! samples twice per run (start and end) and skips the O(m²) Lyapunov function. Each
//! run includes building its agents, so the large rings run enough steps (10⁶
//! agent-steps) for the stepping to dominate.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use formation_sim::runner::NoHooks;
use formation_sim::scenario::bundled;
use formation_sim::{Runner, Scenario};

fn scenario(graph: &str, agents: u32, steps: u64) -> Scenario {
    let text = format!(
        r#"name = "bench"
seed = 1
duration = {duration}
step = 0.001
[agents]
kind = "rigid_body"
count = {agents}
inertia = {{ kind = "uniform", min = 0.5, max = 1.5 }}
attitude = {{ kind = "random_angle", max_angle = 2.5 }}
[graph]
{graph}
[law]
kind = "optimal_norm_adaptive"
mu = 5.0
alpha = 1.0
[record]
every = {steps}
[observer]
lyapunov = false
"#,
        duration = steps as f64 * 0.001,
    );
    Scenario::from_toml(&text).unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim_rk4_optimal_norm_adaptive_f64");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));

    // The bundled tree scenario, shortened to 2000 steps.
    let text = bundled("fig3_11_tree13_optimal_adaptive").unwrap();
    let mut tree = Scenario::from_toml(&format!("{text}\n[observer]\nlyapunov = false\n")).unwrap();
    tree.duration = 2.0;
    tree.record.every = 2000;
    let cases = [
        ("tree_13".to_owned(), tree),
        (
            "ring_100".to_owned(),
            scenario("kind = \"ring\"", 100, 1000),
        ),
        (
            "ring_1000".to_owned(),
            scenario("kind = \"ring\"", 1000, 1000),
        ),
        (
            "ring_10000".to_owned(),
            scenario("kind = \"ring\"", 10_000, 100),
        ),
    ];
    for (name, s) in cases {
        let work = s.steps() * u64::from(s.agent_count());
        let runner = Runner::new(s).unwrap();
        g.throughput(Throughput::Elements(work));
        g.bench_function(name, |b| {
            b.iter(|| black_box(runner.run(&mut NoHooks).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
