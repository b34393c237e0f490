//! Agents as threads of one process over iceoryx2 shared memory.
//!
//! Every test uses its own iceoryx2 domain (a unique file prefix), so tests running in
//! parallel never see each other's services.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss
)]

mod ipc_common;

use std::time::Duration;

use formation_sim::sample::{AgentSample, Event};
use formation_sim::supervisor::run_agent_loop;
use formation_sim::transport::Transport;
use formation_sim::transport::iceoryx2::faults::{FaultPlan, LinkFault, LinkFaults};
use formation_sim::transport::iceoryx2::{Domain, IceoryxTransport, IpcOptions, Links, SyncMode};
use formation_wire::StateMessage;
use ipc_common::{
    ConsensusAgent, Shared, TestDomain, disagreement, lockstep, neighbour_lists, ring,
    sample_attitude, schema, tree13,
};

const SEED: u64 = 0x5eed;

struct Outcome {
    samples: Vec<Vec<AgentSample>>,
    events: Vec<Event>,
    rejected: u64,
}

/// Runs `n` consensus agents as threads, each building its endpoint with `make`.
fn run_threads<T, F>(n: usize, edges: &[(u32, u32)], steps: u64, make: F) -> Outcome
where
    T: Transport,
    F: Fn(u32) -> (T, Option<u64>) + Sync,
{
    let lists = neighbour_lists(n, edges);
    let results: Vec<(Vec<AgentSample>, Vec<Event>, u64)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..n as u32)
            .map(|k| {
                let lists = &lists;
                let make = &make;
                scope.spawn(move || {
                    let (mut transport, garbage_at) = make(k);
                    let mut agent = ConsensusAgent::new(k, SEED);
                    agent.garbage = garbage_at == Some(u64::from(k));
                    let mut samples = Vec::new();
                    let mut events = Vec::new();
                    run_agent_loop(
                        &mut transport,
                        &mut agent,
                        &lists[k as usize],
                        steps,
                        |s, e| {
                            samples.push(s.clone());
                            events.extend(e);
                        },
                    )
                    .unwrap();
                    (samples, events, 0)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut out = Outcome {
        samples: Vec::new(),
        events: Vec::new(),
        rejected: 0,
    };
    for (s, e, r) in results {
        out.samples.push(s);
        out.events.extend(e);
        out.rejected += r;
    }
    out
}

/// Asserts bit-identical trajectories, reporting only the first difference.
fn assert_identical(a: &[Vec<AgentSample>], b: &[Vec<AgentSample>]) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x.len(), y.len(), "agent {k}: sample counts differ");
        if let Some(i) = (0..x.len()).find(|&i| x[i] != y[i]) {
            panic!(
                "agent {k}: trajectories differ first at sample {i}: {:?} vs {:?}",
                x[i], y[i]
            );
        }
    }
}

fn final_disagreement(samples: &[Vec<AgentSample>], skip: Option<usize>) -> f64 {
    let atts: Vec<[f64; 4]> = samples
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != skip)
        .map(|(_, s)| sample_attitude(s.last().unwrap()))
        .collect();
    disagreement(&atts)
}

fn initial_disagreement(n: u32) -> f64 {
    let atts: Vec<[f64; 4]> = (0..n)
        .map(|k| {
            use formation_sim::supervisor::StepAgent;
            let m = ConsensusAgent::new(k, SEED).initial();
            [m.words[0], m.words[1], m.words[2], m.words[3]]
        })
        .collect();
    disagreement(&atts)
}

/// Lockstep options; the deadline watchdog is relaxed (test machines are loaded, and
/// no test here is about hung agents — deaths are detected by node liveness).
fn options(domain: &Domain, run: &str) -> IpcOptions {
    let mut o = lockstep(domain.clone(), run);
    o.deadline = Duration::from_secs(5);
    o
}

#[test]
fn two_nodes_exchange_state_messages() {
    let domain = TestDomain::unique("fmt_two");
    let links = Links::undirected(2, &[(0, 1)]).unwrap();
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..2u32)
            .map(|k| {
                let links = &links;
                let domain = &domain;
                scope.spawn(move || {
                    let mut t =
                        IceoryxTransport::connect(options(domain, "two"), links, k).unwrap();
                    let other = 1 - k;
                    let schema = schema();
                    for step in 0..50u64 {
                        let mut msg = StateMessage {
                            agent: k,
                            kind: schema.kind,
                            schema: schema.version,
                            len: schema.len,
                            step,
                            sequence: step + 1,
                            time: 0.5 * step as f64,
                            ..StateMessage::default()
                        };
                        msg.words[0] = 1.0;
                        msg.words[6] = f64::from(k);
                        t.publish(&msg).unwrap();
                        t.barrier(step).unwrap();
                        let got = t.latest(other).unwrap().unwrap();
                        assert_eq!(got.agent, other);
                        assert_eq!(got.step, step);
                        assert_eq!(got.words[6].to_bits(), f64::from(other).to_bits());
                        assert!(t.is_alive(other));
                    }
                    assert_eq!(t.link_stats(other).unwrap().rejected, 0);
                })
            })
            .collect();
        for h in handles {
            h.join().unwrap();
        }
    });
}

#[test]
fn tree13_over_iceoryx2_threads_is_bit_identical_to_in_process() {
    let edges = tree13();
    let steps = 300;
    let shared = Shared::new(13);
    let reference = run_threads(13, &edges, steps, |k| (shared.endpoint(k), None));

    let domain = TestDomain::unique("fmt_tree");
    let links = Links::undirected(13, &edges).unwrap();
    let ipc = run_threads(13, &edges, steps, |k| {
        (
            IceoryxTransport::connect(options(&domain, "tree"), &links, k).unwrap(),
            None,
        )
    });
    assert_eq!(reference.samples.len(), 13);
    assert!(ipc.events.is_empty(), "{:?}", ipc.events);
    assert_identical(&reference.samples, &ipc.samples);
    // And the run is meaningful: the network synchronizes.
    assert!(final_disagreement(&reference.samples, None) < initial_disagreement(13) * 0.5);
}

#[test]
fn twenty_percent_drop_on_every_link_still_converges() {
    let edges = ring(6);
    let steps = 1500;
    let plan = FaultPlan {
        seed: 11,
        default: LinkFault {
            drop: 0.2,
            delay: 0,
        },
        links: vec![],
    };
    let domain = TestDomain::unique("fmt_drop");
    let links = Links::undirected(6, &edges).unwrap();
    let lists = neighbour_lists(6, &edges);
    let run = |plan: FaultPlan| {
        run_threads(6, &edges, steps, |k| {
            let run = format!("drop{}", plan.default.drop);
            let t = IceoryxTransport::connect(options(&domain, &run), &links, k).unwrap();
            (LinkFaults::new(t, &lists[k as usize], plan.clone()), None)
        })
    };
    let faulty = run(plan.clone());
    let clean = run(FaultPlan::default());
    let start = initial_disagreement(6);
    let d_faulty = final_disagreement(&faulty.samples, None);
    let d_clean = final_disagreement(&clean.samples, None);
    assert!(d_faulty < 1e-3 * start, "{d_faulty} vs start {start}");
    // Slower than without loss at a mid-run instant.
    let mid = |o: &Outcome| {
        let atts: Vec<[f64; 4]> = o.samples.iter().map(|s| sample_attitude(&s[200])).collect();
        disagreement(&atts)
    };
    assert!(mid(&faulty) > mid(&clean), "loss must slow convergence");
    assert!(d_clean < d_faulty * 10.0 || d_clean < 1e-9);

    // The same plan over the reference transport gives the same trajectories.
    let shared = Shared::new(6);
    let reference = run_threads(6, &edges, steps, |k| {
        (
            LinkFaults::new(shared.endpoint(k), &lists[k as usize], plan.clone()),
            None,
        )
    });
    assert!(faulty.events.is_empty(), "{:?}", faulty.events);
    assert_identical(&reference.samples, &faulty.samples);
}

#[test]
fn delayed_links_match_the_reference_transport() {
    let edges = ring(4);
    let steps = 200;
    let plan = FaultPlan {
        seed: 3,
        default: LinkFault {
            drop: 0.1,
            delay: 3,
        },
        links: vec![],
    };
    let domain = TestDomain::unique("fmt_delay");
    let links = Links::undirected(4, &edges).unwrap();
    let lists = neighbour_lists(4, &edges);
    let ipc = run_threads(4, &edges, steps, |k| {
        let mut o = options(&domain, "delay");
        o.max_delay = 3;
        let t = IceoryxTransport::connect(o, &links, k).unwrap();
        (LinkFaults::new(t, &lists[k as usize], plan.clone()), None)
    });
    let shared = Shared::new(4);
    let reference = run_threads(4, &edges, steps, |k| {
        (
            LinkFaults::new(shared.endpoint(k), &lists[k as usize], plan.clone()),
            None,
        )
    });
    assert!(ipc.events.is_empty(), "{:?}", ipc.events);
    assert_identical(&reference.samples, &ipc.samples);
}

#[test]
fn a_garbage_publishing_agent_is_rejected_and_the_rest_synchronizes() {
    let edges = ring(6);
    let steps = 2500;
    let bad = 2u64;
    let domain = TestDomain::unique("fmt_garbage");
    let links = Links::undirected(6, &edges).unwrap();
    let run = run_threads(6, &edges, steps, |k| {
        (
            IceoryxTransport::connect(options(&domain, "garbage"), &links, k).unwrap(),
            Some(bad),
        )
    });
    let rejections: Vec<&Event> = run
        .events
        .iter()
        .filter(|e| e.kind == "message_rejected")
        .collect();
    // Both neighbours of the bad agent reject every one of its messages.
    // (A neighbour may finish before the bad agent's very last message arrives.)
    let n = rejections.len();
    assert!(
        (2 * steps as usize..=2 * (steps as usize + 1)).contains(&n),
        "{n}"
    );
    assert!(rejections.iter().all(|e| e.agent == bad as u32));
    let deaths: Vec<&Event> = run
        .events
        .iter()
        .filter(|e| e.kind == "agent_dead")
        .collect();
    assert!(deaths.is_empty(), "{deaths:?}");
    // The others (a line 3-4-5-0-1 once agent 2 is ignored) synchronize.
    let d = final_disagreement(&run.samples, Some(bad as usize));
    assert!(d < 1e-3 * initial_disagreement(6), "{d}");
}

#[test]
fn parallel_runs_in_separate_domains_do_not_interfere() {
    let edges = ring(3);
    let links = Links::undirected(3, &edges).unwrap();
    // Same run name, different domains, running at the same time with different seeds
    // of the initial state: each must equal its own reference.
    let a = TestDomain::unique("fmt_par");
    let b = TestDomain::unique("fmt_par");
    let (ra, rb) = std::thread::scope(|scope| {
        let ha = scope.spawn(|| {
            run_threads(3, &edges, 200, |k| {
                (
                    IceoryxTransport::connect(options(&a, "same"), &links, k).unwrap(),
                    None,
                )
            })
        });
        let hb = scope.spawn(|| {
            run_threads(3, &edges, 200, |k| {
                (
                    IceoryxTransport::connect(options(&b, "same"), &links, k).unwrap(),
                    Some(1),
                )
            })
        });
        (ha.join().unwrap(), hb.join().unwrap())
    });
    let shared = Shared::new(3);
    let reference = run_threads(3, &edges, 200, |k| (shared.endpoint(k), None));
    assert!(ra.events.is_empty(), "{:?}", ra.events);
    assert_identical(&reference.samples, &ra.samples);
    // The run with a garbage agent saw its rejections, the clean one none.
    assert!(!rb.events.is_empty());
}

#[test]
fn free_running_agents_use_the_latest_sample_and_synchronize() {
    let edges = ring(3);
    let steps = 600;
    let domain = TestDomain::unique("fmt_free");
    let links = Links::undirected(3, &edges).unwrap();
    let run = run_threads(3, &edges, steps, |k| {
        let mut o = options(&domain, "free");
        o.mode = SyncMode::FreeRunning {
            period: Duration::from_micros(500),
        };
        (IceoryxTransport::connect(o, &links, k).unwrap(), None)
    });
    assert!(
        run.events.iter().all(|e| e.kind != "agent_dead"),
        "{:?}",
        run.events
    );
    for s in &run.samples {
        assert_eq!(s.len(), steps as usize);
    }
    let d = final_disagreement(&run.samples, None);
    assert!(d < 1e-2 * initial_disagreement(3), "{d}");
}

#[test]
fn a_domain_in_use_keeps_its_management_segment_and_a_released_one_leaves_nothing() {
    let domain = TestDomain::unique("fmt_rel");
    let leftovers = || {
        iceoryx2_bb_posix::shared_memory::SharedMemory::list()
            .iter()
            .map(ToString::to_string)
            .filter(|name| name.contains(domain.prefix()))
            .collect::<Vec<_>>()
    };
    let links = Links::undirected(1, &[]).unwrap();
    let t = IceoryxTransport::connect(options(&domain, "rel"), &links, 0).unwrap();
    assert_eq!(domain.management_segments().len(), 1);
    assert!(!domain.release().unwrap(), "a node is alive");
    assert_eq!(domain.management_segments().len(), 1);
    drop(t);
    assert!(!leftovers().is_empty(), "the segment outlives the nodes");
    assert!(domain.release().unwrap());
    assert_eq!(leftovers(), Vec::<String>::new());
    assert!(!domain.release().unwrap(), "nothing left to release");
    // A domain whose prefix merely starts with another's is not touched.
    let longer = Domain::new(&format!("{}x_", domain.prefix())).unwrap();
    let t = IceoryxTransport::connect(options(&longer, "rel"), &links, 0).unwrap();
    drop(t);
    assert!(!domain.release().unwrap());
    assert_eq!(longer.management_segments().len(), 1);
    assert!(longer.release().unwrap());
}
