//! The re-derived Lyapunov rates hold with equality: along the exact laws (no
//! disturbance, `σ = 0`)
//! ```text
//! V̇ = −Σₖ (μl − 1/(2α)) ‖sₖ‖² + (1/(2α)) (‖Ωₖʳ‖² + ‖Fₖ‖²)      (F → G for (3.47), (3.67))
//! ```
//! checked against a central difference of `V` over one RKMK4 step `±h` (`h = 1e-4`,
//! error `O(h²)`; tolerance `1e-6` relative). This pins the factor `1/α` of the
//! potential's rate (printed `2/α` in (3.15)–(3.16)) and the orientation of the
//! adaptation gradient (printed transposed in (3.20)); the printed orientation fails
//! the same check on a non-symmetric estimate.
#![allow(clippy::pedantic, clippy::unwrap_used)]

mod harness;

use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error};
use formation_so3::rigid_body::{AgentLaw, AttitudeNeighbor, Output, RigidBodyState};
use formation_so3::sync::*;
use harness::*;
use nalgebra::{Matrix3, Vector3};

const H: f64 = 1e-4;

fn central<E: Integrable<f64>, L>(
    net: &Net<f64, E>,
    laws: &[L],
    v: impl Fn(&Net<f64, E>) -> f64,
) -> f64
where
    L: AgentLaw<
            f64,
            State = RigidBodyState<f64>,
            Input = (),
            Message = RigidBodyState<f64>,
            Estimate = E,
            Command = Vector3<f64>,
        >,
{
    let mut fwd = net.clone();
    fwd.step(laws, H, &no_disturbance, &mut identity_recv);
    let mut back = net.clone();
    back.step(laws, -H, &no_disturbance, &mut identity_recv);
    (v(&fwd) - v(&back)) / (2.0 * H)
}

fn start<E>(est: impl Fn(usize) -> E) -> Net<f64, E> {
    let mut rng = Rng(99);
    let w0: Vec<_> = (0..4).map(|_| Vector3::z() + rng.vec3()).collect();
    network(
        &attitudes(3, 4, 1.5),
        &w0,
        &[(0, 1), (1, 2), (2, 3), (0, 2)],
        est,
    )
}

fn nonsymmetric(k: usize) -> Matrix3<f64> {
    Matrix3::new(0.5, 0.2, -0.1, -0.15, 0.6, 0.05, 0.1, -0.2, 0.7) * (1.0 + 0.1 * k as f64)
}

fn sync() -> SyncGains<f64> {
    SyncGains::try_new(2.0, 1.5, 0.7, Vector3::z()).unwrap()
}

/// `Σ (μl − 1/(2α))‖s‖² + (1/(2α))(‖Ωʳ‖² + ‖G‖²)` with the half-angle `G`.
fn w_half_angle<E: Integrable<f64>>(net: &Net<f64, E>, g: &SyncGains<f64>) -> f64 {
    let st = net.states();
    let hi = 1.0 / (2.0 * g.alpha());
    let z = Vector3::zeros();
    (0..st.len())
        .map(|k| {
            let gk: Vector3<f64> = net.adjacency[k]
                .iter()
                .map(|&(j, a)| {
                    half_angle_error(
                        &st[k].attitude,
                        &st[j].attitude,
                        &z,
                        &z,
                        AntipodalPolicy::Printed,
                    )
                    .vector
                        * a
                })
                .sum::<Vector3<f64>>()
                * g.alpha();
            let or = st[k].omega - g.omega_d();
            let s = or - gk;
            (g.mu() * g.l() - hi) * s.norm_squared() + hi * (or.norm_squared() + gk.norm_squared())
        })
        .sum()
}

#[test]
fn given_a_nonsymmetric_estimate_when_law_3_13_3_20_acts_then_v_3_14_decreases_exactly_at_the_rederived_rate()
 {
    let g = sync();
    let a = Adaptation::try_new(0.8, 0.0).unwrap();
    let net: Net<f64, Matrix3<f64>> = start(nonsymmetric);
    let laws = vec![
        TraceAdaptive {
            sync: g,
            adaptation: a
        };
        4
    ];
    let v = |n: &Net<f64, Matrix3<f64>>| {
        trace_lyapunov(
            &n.states(),
            &n.inertias(),
            &n.estimates(),
            n.weight(),
            &g,
            &a,
        )
    };
    let w = trace_robust_measure(
        &net.states(),
        &net.inertias(),
        &net.estimates(),
        net.weight(),
        &g,
        &a,
    );
    let vdot = central(&net, &laws, v);
    eprintln!("(3.13)+(3.20) exact gradient: V̇ = {vdot}, −W = {}", -w);
    assert!((vdot + w).abs() <= 1e-6 * w, "V̇ = {vdot}, −W = {}", -w);
}

/// (3.20) as printed: `Ĵ̇ = −d[Ḟsᵀ + Ω(s×Ω)ᵀ]`, the transpose of the exact gradient.
#[derive(Clone, Copy)]
struct Printed320(TraceAdaptive<f64>);
impl AgentLaw<f64> for Printed320 {
    type State = RigidBodyState<f64>;
    type Input = ();
    type Message = RigidBodyState<f64>;
    type Estimate = Matrix3<f64>;
    type Command = Vector3<f64>;
    fn broadcast(&self, own: &RigidBodyState<f64>, _: &Matrix3<f64>) -> RigidBodyState<f64> {
        *own
    }
    fn output(
        &self,
        t: f64,
        own: &RigidBodyState<f64>,
        _input: &(),
        e: &Matrix3<f64>,
        n: &[AttitudeNeighbor<f64>],
    ) -> Output<Vector3<f64>, Matrix3<f64>> {
        let out = self.0.output(t, own, &(), e, n);
        Output {
            command: out.command,
            estimate_rate: out.estimate_rate.transpose(),
        }
    }
}

#[test]
fn given_a_nonsymmetric_estimate_when_3_20_is_used_as_printed_then_the_rate_of_v_3_14_is_off() {
    let g = SyncGains::try_new(2.0, 1.5, 1.0, Vector3::z()).unwrap();
    let a = Adaptation::try_new(0.8, 0.0).unwrap();
    let net: Net<f64, Matrix3<f64>> = start(nonsymmetric);
    let laws = vec![
        Printed320(TraceAdaptive {
            sync: g,
            adaptation: a
        });
        4
    ];
    let v = |n: &Net<f64, Matrix3<f64>>| {
        trace_lyapunov(
            &n.states(),
            &n.inertias(),
            &n.estimates(),
            n.weight(),
            &g,
            &a,
        )
    };
    let w = trace_robust_measure(
        &net.states(),
        &net.inertias(),
        &net.estimates(),
        net.weight(),
        &g,
        &a,
    );
    let vdot = central(&net, &laws, v);
    eprintln!("(3.20) as printed: V̇ = {vdot}, re-derived −W = {}", -w);
    assert!((vdot + w).abs() > 1e-3 * w, "V̇ = {vdot}, −W = {}", -w);
}

#[test]
fn given_known_inertia_when_law_3_47_acts_then_v_3_48_decreases_exactly_at_the_rate_3_56() {
    let g = sync();
    let net: Net<f64, ()> = start(|_| ());
    let laws: Vec<_> = (0..4)
        .map(|k| HalfAngleKnownInertia {
            sync: g,
            inertia: Inertia::try_new(inertia(k)).unwrap(),
            policy: AntipodalPolicy::Printed,
        })
        .collect();
    let v = |n: &Net<f64, ()>| {
        half_angle_lyapunov(
            &n.states(),
            &n.inertias(),
            n.weight(),
            &g,
            AntipodalPolicy::Printed,
        )
    };
    let w = w_half_angle(&net, &g);
    let vdot = central(&net, &laws, v);
    assert!((vdot + w).abs() <= 1e-6 * w, "V̇ = {vdot}, −W = {}", -w);
}

#[test]
fn given_a_symmetric_estimate_when_law_3_67_3_73_acts_then_v_3_68_decreases_exactly_at_the_rate_3_75()
 {
    let g = sync();
    let a = Adaptation::try_new(0.8, 0.0).unwrap();
    let net: Net<f64, Matrix3<f64>> = start(|k| {
        let m = nonsymmetric(k);
        (m + m.transpose()) * 0.5
    });
    let laws = vec![
        HalfAngleAdaptive {
            sync: g,
            adaptation: a,
            policy: AntipodalPolicy::Printed
        };
        4
    ];
    let v = |n: &Net<f64, Matrix3<f64>>| {
        half_angle_adaptive_lyapunov(
            &n.states(),
            &n.inertias(),
            &n.estimates(),
            n.weight(),
            &g,
            &a,
            AntipodalPolicy::Printed,
        )
    };
    let w = w_half_angle(&net, &g);
    let vdot = central(&net, &laws, v);
    assert!((vdot + w).abs() <= 1e-6 * w, "V̇ = {vdot}, −W = {}", -w);
}
