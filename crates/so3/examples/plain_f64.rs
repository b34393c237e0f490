//! Attitude synchronization with std and `f64`: six rigid bodies on a ring under the
//! adaptive half-angle law (3.67) with the inertia adaptation (3.73), each body's true
//! inertia unknown to its law. Prints the largest angle between two agents as the
//! network synchronizes.
//!
//! ```sh
//! cargo run --release -p formation-so3 --example plain_f64
//! ```

use formation_so3::SO3;
use formation_so3::attitude_error::AntipodalPolicy;
use formation_so3::dynamics::{Inertia, angular_acceleration};
use formation_so3::integrator::rkmk4_step;
use formation_so3::nalgebra::{Matrix3, Vector3};
use formation_so3::rigid_body::{RigidBodyState, neighbor};
use formation_so3::sync::{Adaptation, HalfAngleAdaptive, SyncGains};

struct Agent {
    attitude: SO3<f64>,
    omega: Vector3<f64>,
    /// The law's inertia estimate `Ĵ`.
    j_hat: Matrix3<f64>,
    /// The true inertia (the plant's, not the law's).
    inertia: Inertia<f64>,
}

fn disagreement(agents: &[Agent]) -> f64 {
    agents
        .iter()
        .flat_map(|a| agents.iter().map(|b| a.attitude.angle_to(&b.attitude)))
        .fold(0.0, f64::max)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n = 6;
    let law = HalfAngleAdaptive {
        sync: SyncGains::try_new(5.0, 1.0, 1.0, Vector3::zeros())?,
        adaptation: Adaptation::try_new(1.0, 0.0)?,
        policy: AntipodalPolicy::Printed,
    };
    let mut agents = (0..6_u8)
        .map(|k| {
            let k = f64::from(k);
            Ok(Agent {
                attitude: SO3::exp(&Vector3::new(0.4 * k.sin(), 0.3 * k.cos(), 0.2 * k - 0.5)),
                omega: Vector3::zeros(),
                j_hat: Matrix3::identity(),
                inertia: Inertia::try_from_principal(&Vector3::new(1.0 + 0.1 * k, 1.2, 0.8))?,
            })
        })
        .collect::<Result<Vec<_>, formation_so3::dynamics::InertiaError>>()?;
    let h = 0.01;
    println!("{:>6} {:>12}", "t [s]", "angle [rad]");
    for tick in 0..=2000_u32 {
        let t = f64::from(tick) * h;
        if tick % 400 == 0 {
            println!("{t:>6.1} {:>12.3e}", disagreement(&agents));
        }
        // The neighbours' broadcasts of this tick, the same for every agent.
        let outputs: Vec<_> = (0..n)
            .map(|k| {
                let own = &agents[k];
                let heard: Vec<_> = [(k + n - 1) % n, (k + 1) % n]
                    .iter()
                    .map(|&j| neighbor(1.0, agents[j].attitude, agents[j].omega))
                    .collect();
                let state = RigidBodyState {
                    attitude: own.attitude,
                    omega: own.omega,
                };
                law.torque(&state, &own.j_hat, &heard)
            })
            .collect();
        for (a, out) in agents.iter_mut().zip(outputs) {
            let u = out.command;
            (a.attitude, a.omega) = rkmk4_step(&a.attitude, &a.omega, t, h, |_, _, w| {
                angular_acceleration(&a.inertia, w, &u)
            });
            a.j_hat += out.estimate_rate * h; // Euler on the adaptation (3.73)
        }
    }
    Ok(())
}
