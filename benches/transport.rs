//! Transport benchmarks: one-hop latency over iceoryx2 with blocking waits, and lockstep
//! steps per second for 3, 13 and 50 agents (a ring) as threads and as processes,
//! against the in-process transport.
//!
//! Every network is set up once per benchmark (nodes, services, ports, the rendezvous
//! and a warm-up) and then measured over many steps: each criterion iteration is one
//! lockstep step of the whole network. The driver sends every agent "run `n` more
//! steps" and times until every agent has reported back (wall clock of the driver).
//!
//! Process networks re-execute this bench binary with the agent's parameters in an
//! environment variable; commands go to an agent process's stdin, its replies come from
//! its stdout.
//!
//! Knobs (environment, overriding the defaults of [`IpcOptions::lockstep`] in the
//! default cases): `FORMATION_BENCH_SPIN_US` (spin before blocking),
//! `FORMATION_BENCH_YIELD_US` (yield before blocking), `FORMATION_BENCH_POLL_MS`
//! (liveness poll). Select cases with criterion's name filter as usual; a network is
//! only set up for a case that runs.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;
use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion};
use formation_sim::kinds::{MessageSchema, any_content};
use formation_sim::transport::Transport;
use formation_sim::transport::iceoryx2::{Domain, IceoryxTransport, IpcOptions, Links};
use formation_sim::transport::inproc::InprocBus;
use formation_wire::StateMessage;

const ENV: &str = "FORMATION_BENCH_AGENT";

/// Lockstep steps every network runs once after setup, before any measurement.
const WARMUP: u64 = 300;

fn ring(n: u32) -> Vec<(u32, u32)> {
    (0..n).map(|i| (i, (i + 1) % n)).collect()
}

/// The schema of the bench's messages: the default, empty one (only the headers
/// travel and are checked).
const EMPTY: MessageSchema = MessageSchema {
    kind: 0,
    version: 0,
    len: 0,
    check: any_content,
};

fn env_duration_us(name: &str) -> Option<Duration> {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .map(Duration::from_micros)
}

fn options(domain: &Domain, run: &str) -> IpcOptions {
    let mut o = IpcOptions::lockstep(domain.clone(), run, EMPTY);
    o.deadline = Duration::from_secs(30);
    o.connect_timeout = Duration::from_secs(60);
    if let Some(d) = env_duration_us("FORMATION_BENCH_SPIN_US") {
        o.spin = d;
    }
    if let Some(d) = env_duration_us("FORMATION_BENCH_YIELD_US") {
        o.yield_for = d;
    }
    if let Some(ms) = std::env::var("FORMATION_BENCH_POLL_MS")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        o.liveness_poll = Duration::from_millis(ms);
    }
    o
}

/// One agent's side of a lockstep network without any law, the same transport calls as
/// the agent loop: barrier on exchange `k`, read the neighbours' exchange `k`, publish
/// `k + 1`. Runs the warm-up, then one batch per command; `reply` gets each batch's time.
fn agent<T: Transport>(
    t: &mut T,
    neighbours: &[u32],
    commands: impl Iterator<Item = u64>,
    mut reply: impl FnMut(Duration),
) {
    let mut msg = StateMessage {
        agent: t.agent(),
        ..StateMessage::default()
    };
    t.publish(&msg).unwrap();
    let mut k = 0;
    let mut run = |t: &mut T, steps: u64| {
        for _ in 0..steps {
            t.barrier(k).unwrap();
            for &j in neighbours {
                black_box(t.receive(j, k).unwrap());
            }
            k += 1;
            msg.step = k;
            t.publish(&msg).unwrap();
        }
    };
    run(t, WARMUP);
    reply(Duration::ZERO);
    for steps in commands {
        let start = Instant::now();
        run(t, steps);
        reply(start.elapsed());
    }
}

/// A network set up once, driven batch by batch.
trait Net {
    /// Runs `steps` more lockstep steps on every agent; the driver's wall time.
    fn run(&mut self, steps: u64) -> Duration;
}

/// Agents as threads of this process, each owning its endpoint.
struct ThreadNet {
    commands: Vec<mpsc::Sender<u64>>,
    replies: mpsc::Receiver<Duration>,
    handles: Vec<JoinHandle<()>>,
    /// Released when the network is dropped.
    domain: Option<Domain>,
}

impl ThreadNet {
    /// `make(k)` builds agent `k`'s endpoint inside its thread (iceoryx2 endpoints
    /// rendezvous with their neighbours, so all must connect concurrently).
    fn launch<T: Transport + 'static>(
        n: u32,
        make: impl Fn(u32) -> T + Send + Sync + Clone + 'static,
    ) -> Self {
        let links = Links::undirected(n as usize, &ring(n)).unwrap();
        let (reply_tx, replies) = mpsc::channel();
        let mut commands = Vec::new();
        let mut handles = Vec::new();
        for k in 0..n {
            let (tx, rx) = mpsc::channel::<u64>();
            commands.push(tx);
            let neighbours = links.neighbors(k).to_vec();
            let reply = reply_tx.clone();
            let make = make.clone();
            handles.push(std::thread::spawn(move || {
                let mut t = make(k);
                agent(&mut t, &neighbours, rx.into_iter(), |d| {
                    reply.send(d).unwrap();
                });
            }));
        }
        let net = Self {
            commands,
            replies,
            handles,
            domain: None,
        };
        for _ in 0..n {
            net.replies.recv().unwrap();
        }
        net
    }
}

impl Net for ThreadNet {
    fn run(&mut self, steps: u64) -> Duration {
        let start = Instant::now();
        for c in &self.commands {
            c.send(steps).unwrap();
        }
        for _ in &self.commands {
            self.replies.recv().unwrap();
        }
        start.elapsed()
    }
}

impl Drop for ThreadNet {
    fn drop(&mut self) {
        self.commands.clear();
        for h in self.handles.drain(..) {
            h.join().unwrap();
        }
        if let Some(d) = &self.domain {
            d.release().unwrap();
        }
    }
}

fn inproc_threads(n: u32) -> ThreadNet {
    let links = Links::undirected(n as usize, &ring(n)).unwrap();
    let bus = InprocBus::new(n as usize);
    ThreadNet::launch(n, move |k| bus.endpoint(k, links.neighbors(k).to_vec()))
}

fn ipc_threads(n: u32, block_at_once: bool) -> ThreadNet {
    let domain = Domain::unique("fmb_thr").unwrap();
    let links = Links::undirected(n as usize, &ring(n)).unwrap();
    let d = domain.clone();
    let mut net = ThreadNet::launch(n, move |k| {
        let mut o = options(&domain, "thr");
        if block_at_once {
            o.yield_for = Duration::ZERO;
        }
        IceoryxTransport::connect(o, &links, k).unwrap()
    });
    net.domain = Some(d);
    net
}

/// Agents as processes: one child per agent, commanded through its stdin.
struct ProcessNet {
    children: Vec<(Child, ChildStdin, BufReader<ChildStdout>)>,
    domain: Domain,
}

impl ProcessNet {
    /// `n` agent processes; `block_at_once` turns the yield phase off.
    fn launch(n: u32, block_at_once: bool) -> Self {
        let domain = Domain::unique("fmb_proc").unwrap();
        let exe = std::env::current_exe().unwrap();
        let mut children: Vec<_> = (0..n)
            .map(|k| {
                let mut child = Command::new(&exe)
                    .env(
                        ENV,
                        format!("{};{k};{n};{}", domain.prefix(), u8::from(block_at_once)),
                    )
                    .stdin(Stdio::piped())
                    .stdout(Stdio::piped())
                    .stderr(Stdio::inherit())
                    .spawn()
                    .unwrap();
                let stdin = child.stdin.take().unwrap();
                let stdout = BufReader::new(child.stdout.take().unwrap());
                (child, stdin, stdout)
            })
            .collect();
        let mut line = String::new();
        for (_, _, out) in &mut children {
            line.clear();
            out.read_line(&mut line).unwrap();
            assert_eq!(line.trim(), "0", "agent process failed its warm-up");
        }
        Self { children, domain }
    }
}

impl Net for ProcessNet {
    fn run(&mut self, steps: u64) -> Duration {
        let start = Instant::now();
        for (_, stdin, _) in &mut self.children {
            writeln!(stdin, "{steps}").unwrap();
            stdin.flush().unwrap();
        }
        let mut line = String::new();
        for (_, _, out) in &mut self.children {
            line.clear();
            out.read_line(&mut line).unwrap();
            assert!(!line.is_empty(), "an agent process ended early");
        }
        start.elapsed()
    }
}

impl Drop for ProcessNet {
    fn drop(&mut self) {
        for (mut child, stdin, _) in self.children.drain(..) {
            drop(stdin);
            let _ = child.wait();
        }
        self.domain.release().unwrap();
    }
}

/// Entry of an agent process of [`ProcessNet`]: steps on command from stdin until EOF.
fn agent_process(spec: &str) {
    let f: Vec<&str> = spec.split(';').collect();
    let [prefix, k, n, block_at_once] = f[..] else {
        panic!("bad spec {spec}")
    };
    let (k, n): (u32, u32) = (k.parse().unwrap(), n.parse().unwrap());
    let links = Links::undirected(n as usize, &ring(n)).unwrap();
    let mut o = options(&Domain::new(prefix).unwrap(), "proc");
    if block_at_once == "1" {
        o.yield_for = Duration::ZERO;
    }
    let mut t = IceoryxTransport::connect(o, &links, k).unwrap();
    let stdin = std::io::stdin();
    let commands = stdin
        .lock()
        .lines()
        .map_while(Result::ok)
        .map(|l| l.trim().parse::<u64>().unwrap());
    let mut out = std::io::stdout().lock();
    agent(&mut t, links.neighbors(k), commands, |d| {
        writeln!(out, "{}", d.as_nanos()).unwrap();
        out.flush().unwrap();
    });
    if std::env::var_os("FORMATION_BENCH_VERBOSE").is_some() {
        eprintln!("agent {k}: {:?}", t.wait_stats());
    }
}

/// One hop, set up once: a ping-pong of two agents. The pinger publishes exchange
/// `k` and blocks in its barrier; the echo, blocked in its barrier, wakes, reads it and
/// publishes its own `k`, which wakes the pinger. An iteration is one hop: half a round
/// trip.
struct HopNet {
    inner: ThreadNet,
}

impl HopNet {
    fn launch(spin: Duration, yield_for: Duration) -> Self {
        let domain = Domain::unique("fmb_hop").unwrap();
        let links = Links::undirected(2, &[(0, 1)]).unwrap();
        let (reply_tx, replies) = mpsc::channel();
        let mut commands = Vec::new();
        let mut handles = Vec::new();
        for k in 0..2u32 {
            let (tx, rx) = mpsc::channel::<u64>();
            commands.push(tx);
            let reply = reply_tx.clone();
            let (domain, links) = (domain.clone(), links.clone());
            handles.push(std::thread::spawn(move || {
                let mut o = options(&domain, "hop");
                o.spin = spin;
                o.yield_for = yield_for;
                let mut t = IceoryxTransport::connect(o, &links, k).unwrap();
                let mut msg = StateMessage {
                    agent: k,
                    ..StateMessage::default()
                };
                let mut step = 0;
                let mut exchange = |t: &mut IceoryxTransport| {
                    msg.step = step;
                    if k == 0 {
                        t.publish(&msg).unwrap();
                        t.barrier(step).unwrap();
                        black_box(t.receive(1, step).unwrap());
                    } else {
                        t.barrier(step).unwrap();
                        black_box(t.receive(0, step).unwrap());
                        t.publish(&msg).unwrap();
                    }
                    step += 1;
                };
                for _ in 0..WARMUP {
                    exchange(&mut t);
                }
                reply.send(Duration::ZERO).unwrap();
                for n in rx {
                    let start = Instant::now();
                    for _ in 0..n {
                        exchange(&mut t);
                    }
                    reply.send(start.elapsed()).unwrap();
                }
            }));
        }
        for _ in 0..2 {
            replies.recv().unwrap();
        }
        Self {
            inner: ThreadNet {
                commands,
                replies,
                handles,
                domain: Some(domain),
            },
        }
    }
}

impl Net for HopNet {
    fn run(&mut self, hops: u64) -> Duration {
        // One exchange is a round trip, two hops.
        self.inner.run(hops) / 2
    }
}

/// Times `iters` iterations on the network `make` builds the first time criterion runs
/// this benchmark (never, if a filter excludes it); the network lives until `slot` is
/// dropped.
fn bench_net<N: Net>(
    b: &mut criterion::Bencher<'_>,
    slot: &mut Option<N>,
    make: impl FnOnce() -> N,
) {
    let net = slot.get_or_insert_with(make);
    b.iter_custom(|iters| net.run(iters));
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("one_hop_latency");
    let default = IpcOptions::lockstep(Domain::new("unused").unwrap(), "unused", EMPTY);
    for (name, spin, yield_for) in [
        // The defaults: yield while polling, block after `yield_for`.
        ("iceoryx2_threads_default", default.spin, default.yield_for),
        // Asleep in the kernel at once: every hop is a wake-up.
        (
            "iceoryx2_threads_block_at_once",
            Duration::ZERO,
            Duration::ZERO,
        ),
        (
            "iceoryx2_threads_spin20us",
            Duration::from_micros(20),
            Duration::ZERO,
        ),
    ] {
        let mut net = None;
        g.bench_function(name, |b| {
            bench_net(b, &mut net, || HopNet::launch(spin, yield_for));
        });
    }
    g.finish();

    // One iteration = one lockstep step of the whole network.
    let mut g = c.benchmark_group("lockstep_step");
    g.sample_size(20);
    for n in [3u32, 13, 50] {
        let mut net = None;
        g.bench_with_input(BenchmarkId::new("in_process_threads", n), &n, |b, &n| {
            bench_net(b, &mut net, || inproc_threads(n));
        });
        drop(net);
        let mut net = None;
        g.bench_with_input(BenchmarkId::new("iceoryx2_threads", n), &n, |b, &n| {
            bench_net(b, &mut net, || ipc_threads(n, false));
        });
        drop(net);
        let mut net = None;
        g.bench_with_input(BenchmarkId::new("iceoryx2_processes", n), &n, |b, &n| {
            bench_net(b, &mut net, || ProcessNet::launch(n, false));
        });
        drop(net);
        if n == 13 {
            // The same without the yield phase, for comparison.
            let mut net = None;
            g.bench_with_input(
                BenchmarkId::new("iceoryx2_threads_block_at_once", n),
                &n,
                |b, &n| bench_net(b, &mut net, || ipc_threads(n, true)),
            );
            drop(net);
            let mut net = None;
            g.bench_with_input(
                BenchmarkId::new("iceoryx2_processes_block_at_once", n),
                &n,
                |b, &n| bench_net(b, &mut net, || ProcessNet::launch(n, true)),
            );
        }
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
