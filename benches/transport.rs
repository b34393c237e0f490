//! Transport benchmarks: one-hop latency over iceoryx2 with blocking waits, and lockstep
//! steps per second for 3, 13 and 50 agents as threads and as processes, against an
//! in-process transport.
//!
//! Process runs re-execute this bench binary with the agent's parameters in an
//! environment variable; each agent process times its own loop (after the rendezvous),
//! and the slowest agent's time is the run's time.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::{Arc, Barrier, Mutex};
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion};
use formation_sim::supervisor::Supervisor;
use formation_sim::transport::iceoryx2::{Domain, IceoryxTransport, IpcOptions, Links};
use formation_sim::transport::{Transport, TransportError};
use formation_wire::StateMessage;

const ENV: &str = "FORMATION_BENCH_AGENT";

fn ring(n: u32) -> Vec<(u32, u32)> {
    (0..n).map(|i| (i, (i + 1) % n)).collect()
}

fn options(domain: &Domain, run: &str) -> IpcOptions {
    let mut o = IpcOptions::lockstep(domain.clone(), run);
    o.deadline = Duration::from_secs(30);
    o.connect_timeout = Duration::from_secs(60);
    // Busy-poll before blocking; override with FORMATION_BENCH_SPIN_US to explore.
    if let Some(us) = std::env::var("FORMATION_BENCH_SPIN_US")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        o.spin = Duration::from_micros(us);
    }
    if let Some(ms) = std::env::var("FORMATION_BENCH_POLL_MS")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        o.liveness_poll = Duration::from_millis(ms);
    }
    o
}

/// The lockstep loop of one agent without any law: publish, barrier, read neighbours.
fn lockstep<T: Transport>(t: &mut T, neighbours: &[u32], steps: u64) -> Duration {
    let agent = t.agent();
    let mut msg = StateMessage {
        agent,
        ..StateMessage::default()
    };
    t.publish(&msg).unwrap();
    t.barrier(0).unwrap();
    // Untimed warm-up: every agent past its start-up transient.
    let mut start = Instant::now();
    for k in 1..=WARMUP + steps {
        if k == WARMUP + 1 {
            start = Instant::now();
        }
        for &j in neighbours {
            black_box(t.latest(j).unwrap());
        }
        msg.step = k;
        msg.sequence = k;
        t.publish(&msg).unwrap();
        t.barrier(k).unwrap();
    }
    start.elapsed()
}

/// Lockstep steps run before the timed ones.
const WARMUP: u64 = 300;

/// A minimal in-process transport: shared table, global barrier.
#[derive(Clone)]
struct Shared {
    table: Arc<Mutex<Vec<Option<StateMessage>>>>,
    barrier: Arc<Barrier>,
}

struct InProc {
    agent: u32,
    shared: Shared,
}

impl Transport for InProc {
    fn agent(&self) -> u32 {
        self.agent
    }
    fn publish(&mut self, msg: &StateMessage) -> Result<(), TransportError> {
        self.shared.barrier.wait();
        self.shared.table.lock().unwrap()[self.agent as usize] = Some(*msg);
        Ok(())
    }
    fn latest(&mut self, neighbor: u32) -> Result<Option<StateMessage>, TransportError> {
        Ok(self.shared.table.lock().unwrap()[neighbor as usize])
    }
    fn receive(
        &mut self,
        neighbor: u32,
        _step: u64,
    ) -> Result<Option<StateMessage>, TransportError> {
        self.latest(neighbor)
    }
    fn barrier(&mut self, _step: u64) -> Result<(), TransportError> {
        self.shared.barrier.wait();
        Ok(())
    }
    fn is_alive(&self, _neighbor: u32) -> bool {
        true
    }
}

fn neighbour_lists(n: u32) -> Vec<Vec<u32>> {
    let links = Links::undirected(n as usize, &ring(n)).unwrap();
    (0..n).map(|k| links.neighbors(k).to_vec()).collect()
}

/// Runs `n` agents as threads for `steps`; returns the slowest agent's loop time.
fn threads_inproc(n: u32, steps: u64) -> Duration {
    let shared = Shared {
        table: Arc::new(Mutex::new(vec![None; n as usize])),
        barrier: Arc::new(Barrier::new(n as usize)),
    };
    let lists = neighbour_lists(n);
    std::thread::scope(|s| {
        let hs: Vec<_> = (0..n)
            .map(|k| {
                let mut t = InProc {
                    agent: k,
                    shared: shared.clone(),
                };
                let l = &lists[k as usize];
                s.spawn(move || lockstep(&mut t, l, steps))
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).max().unwrap()
    })
}

fn threads_ipc(n: u32, steps: u64) -> Duration {
    let domain = Domain::unique("fmb_thr").unwrap();
    let links = Links::undirected(n as usize, &ring(n)).unwrap();
    std::thread::scope(|s| {
        let hs: Vec<_> = (0..n)
            .map(|k| {
                let (links, domain) = (&links, &domain);
                s.spawn(move || {
                    let mut t =
                        IceoryxTransport::connect(options(domain, "thr"), links, k).unwrap();
                    let l = links.neighbors(k).to_vec();
                    lockstep(&mut t, &l, steps)
                })
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).max().unwrap()
    })
}

fn processes_ipc(n: u32, steps: u64, dir: &Path) -> Duration {
    let domain = Domain::unique("fmb_proc").unwrap();
    let exe = std::env::current_exe().unwrap();
    let mut commands = Vec::new();
    let mut outs = Vec::new();
    for k in 0..n {
        let out = dir.join(format!("{}-{k}.txt", domain.prefix()));
        let mut c = Command::new(&exe);
        c.env(
            ENV,
            format!("{};{k};{n};{steps};{}", domain.prefix(), out.display()),
        )
        .stdout(Stdio::null())
        .stderr(Stdio::inherit());
        commands.push((k, c));
        outs.push(out);
    }
    let sup = Supervisor::launch(commands).unwrap();
    let exits = sup.wait(Duration::from_secs(600)).unwrap();
    assert!(
        exits
            .iter()
            .all(formation_sim::supervisor::AgentExit::succeeded)
    );
    outs.iter()
        .map(|p| Duration::from_nanos(std::fs::read_to_string(p).unwrap().trim().parse().unwrap()))
        .max()
        .unwrap()
}

/// Entry of an agent process of [`processes_ipc`].
fn agent_process(spec: &str) {
    let f: Vec<&str> = spec.split(';').collect();
    let [prefix, k, n, steps, out] = f[..] else {
        panic!("bad spec {spec}")
    };
    let (k, n, steps): (u32, u32, u64) = (
        k.parse().unwrap(),
        n.parse().unwrap(),
        steps.parse().unwrap(),
    );
    let links = Links::undirected(n as usize, &ring(n)).unwrap();
    let mut t =
        IceoryxTransport::connect(options(&Domain::new(prefix).unwrap(), "proc"), &links, k)
            .unwrap();
    let l = links.neighbors(k).to_vec();
    let took = lockstep(&mut t, &l, steps);
    if std::env::var_os("FORMATION_BENCH_VERBOSE").is_some() {
        eprintln!("agent {k}: {steps} steps in {took:?}, {:?}", t.wait_stats());
    }
    std::fs::write(out, took.as_nanos().to_string()).unwrap();
}

/// One hop: agent 0 publishes, agent 1 waits (blocking, after a short spin) and
/// answers; half the round trip.
fn one_hop(iters: u64, spin: Duration) -> Duration {
    let domain = Domain::unique("fmb_hop").unwrap();
    let options = |d: &Domain, r: &str| {
        let mut o = options(d, r);
        o.spin = spin;
        o
    };
    let links = Links::undirected(2, &[(0, 1)]).unwrap();
    std::thread::scope(|s| {
        let links = &links;
        let domain = &domain;
        let echo = s.spawn(move || {
            let mut t = IceoryxTransport::connect(options(domain, "hop"), links, 1).unwrap();
            let mut msg = StateMessage {
                agent: 1,
                ..StateMessage::default()
            };
            for k in 0..=iters {
                t.barrier(k).unwrap();
                msg.step = k;
                msg.sequence = k + 1;
                t.publish(&msg).unwrap();
            }
        });
        let mut t = IceoryxTransport::connect(options(domain, "hop"), links, 0).unwrap();
        // Warm-up exchange 0, then time the rest.
        let mut msg = StateMessage {
            sequence: 1,
            ..StateMessage::default()
        };
        t.publish(&msg).unwrap();
        t.barrier(0).unwrap();
        let start = Instant::now();
        for k in 1..=iters {
            msg.step = k;
            msg.sequence = k + 1;
            t.publish(&msg).unwrap();
            t.barrier(k).unwrap();
        }
        let took = start.elapsed();
        echo.join().unwrap();
        took / 2
    })
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("one_hop_latency");
    g.bench_function("iceoryx2_threads_blocking", |b| {
        b.iter_custom(|i| one_hop(i, Duration::ZERO));
    });
    g.bench_function("iceoryx2_threads_spin20us", |b| {
        b.iter_custom(|i| one_hop(i, Duration::from_micros(20)));
    });
    g.bench_function("iceoryx2_threads_spin1ms", |b| {
        b.iter_custom(|i| one_hop(i, Duration::from_millis(1)));
    });
    g.finish();

    // One iteration = one lockstep step of the whole network.
    let dir = std::env::temp_dir();
    let mut g = c.benchmark_group("lockstep_step");
    for n in [3u32, 13, 50] {
        g.bench_with_input(BenchmarkId::new("in_process_threads", n), &n, |b, &n| {
            b.iter_custom(|iters| threads_inproc(n, iters));
        });
        g.bench_with_input(BenchmarkId::new("iceoryx2_threads", n), &n, |b, &n| {
            b.iter_custom(|iters| threads_ipc(n, iters));
        });
        g.bench_with_input(BenchmarkId::new("iceoryx2_processes", n), &n, |b, &n| {
            b.iter_custom(|iters| processes_ipc(n, iters, &dir));
        });
    }
    g.finish();
}

fn main() {
    if let Ok(spec) = std::env::var(ENV) {
        agent_process(&spec);
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
}
