//! Firmware-style attitude synchronization: four spacecraft on a ring, `f32`, no heap.
//!
//! Everything under [`firmware`] is what a flight computer would run: it uses `core`
//! only (no `std`, no `alloc`), keeps its state in fixed-size arrays, never panics, and
//! calls the half-angle law with known inertia (3.47) of `formation_so3::sync` once per
//! control tick with the neighbours' last broadcast. Built with
//! `formation-so3 = { default-features = false, features = ["libm"] }` it links into a
//! `#![no_std]` image unchanged. `main` plays the part of the bus and the physics
//! (RKMK4 on SO(3), the torque held over the tick) and prints the disagreement.
//!
//! ```sh
//! cargo run --release -p formation-so3 --example firmware_f32
//! ```

/// The flight software: `core` only, fixed-size arrays, no panic.
mod firmware {
    use formation_so3::attitude_error::AntipodalPolicy;
    use formation_so3::nalgebra::{Matrix3, Vector3};
    use formation_so3::rigid_body::{RigidBodyState, neighbor};
    use formation_so3::sync::{HalfAngleKnownInertia, Inertia, SyncGains};
    use formation_so3::{SO3, SO3Error};

    /// Agents on the ring.
    pub const AGENTS: usize = 4;
    /// Neighbours of each agent on the ring.
    pub const NEIGHBOURS: usize = 2;

    /// What every agent broadcasts each tick: its attitude and body rate.
    #[derive(Clone, Copy, Debug)]
    pub struct Broadcast {
        /// Body to inertial.
        pub attitude: SO3<f32>,
        /// Body rate \[rad/s\].
        pub omega: Vector3<f32>,
    }

    /// Why the controller refused to start.
    #[derive(Debug)]
    pub enum ConfigError {
        /// A gain or the inertia was rejected by the law's validated constructor.
        Law(&'static str),
        /// A bad attitude.
        Attitude(SO3Error),
    }

    impl core::fmt::Display for ConfigError {
        fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            match self {
                Self::Law(what) => write!(f, "rejected {what}"),
                Self::Attitude(e) => write!(f, "bad attitude: {e}"),
            }
        }
    }

    /// One agent's controller: the law and who it listens to.
    #[derive(Debug)]
    pub struct Controller {
        law: HalfAngleKnownInertia<f32>,
        neighbours: [usize; NEIGHBOURS],
    }

    impl Controller {
        /// The controller of agent `k` on the ring, inertia `diag(moments)` \[kg·m²\].
        ///
        /// # Errors
        /// [`ConfigError::Law`] for gains or an inertia the law rejects.
        pub fn new(k: usize, moments: [f32; 3]) -> Result<Self, ConfigError> {
            // μ = 2, α = 1, l = 1, no common rate Ω_d.
            let sync = SyncGains::try_new(2.0, 1.0, 1.0, Vector3::zeros())
                .map_err(|_| ConfigError::Law("sync gains"))?;
            let inertia = Inertia::try_new(Matrix3::from_diagonal(&Vector3::from(moments)))
                .map_err(|_| ConfigError::Law("inertia"))?;
            Ok(Self {
                law: HalfAngleKnownInertia {
                    sync,
                    inertia,
                    policy: AntipodalPolicy::Printed,
                },
                neighbours: [(k + AGENTS - 1) % AGENTS, (k + 1) % AGENTS],
            })
        }

        /// One control tick: the body torque \[N·m\] from the own state and the last
        /// broadcasts of every agent (only the neighbours' are read). An out-of-range
        /// neighbour is skipped, never a panic.
        pub fn tick(&self, own: &Broadcast, bus: &[Broadcast; AGENTS]) -> Vector3<f32> {
            let mut heard = [neighbor(0.0, SO3::identity(), Vector3::zeros()); NEIGHBOURS];
            for (slot, j) in heard.iter_mut().zip(self.neighbours) {
                if let Some(m) = bus.get(j) {
                    *slot = neighbor(1.0, m.attitude, m.omega);
                }
            }
            let state = RigidBodyState {
                attitude: own.attitude,
                omega: own.omega,
            };
            self.law.torque(&state, &heard).command
        }
    }

    /// The largest angle \[rad\] between two agents' attitudes.
    pub fn disagreement(bus: &[Broadcast; AGENTS]) -> f32 {
        let mut worst = 0.0_f32;
        for a in bus {
            for b in bus {
                worst = worst.max(a.attitude.angle_to(&b.attitude));
            }
        }
        worst
    }

    /// An attitude from a rotation vector \[rad\], checked.
    ///
    /// # Errors
    /// [`ConfigError::Attitude`] for a non-finite rotation vector.
    pub fn attitude(w: [f32; 3]) -> Result<SO3<f32>, ConfigError> {
        SO3::try_exp(&Vector3::from(w)).map_err(ConfigError::Attitude)
    }
}

use firmware::{AGENTS, Broadcast, Controller};
use formation_so3::dynamics::{Inertia, angular_acceleration};
use formation_so3::integrator::rkmk4_step;
use formation_so3::nalgebra::Vector3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let moments = [
        [0.6, 0.8, 1.0],
        [0.7, 0.7, 1.1],
        [1.0, 0.9, 0.5],
        [0.8, 1.2, 0.9],
    ];
    let start = [
        [0.8, 0.0, 0.0],
        [0.0, -0.7, 0.2],
        [0.1, 0.3, 0.9],
        [-0.5, 0.5, -0.4],
    ];
    let mut controllers = Vec::with_capacity(AGENTS);
    let mut bus = [Broadcast {
        attitude: formation_so3::SO3::identity(),
        omega: Vector3::zeros(),
    }; AGENTS];
    for (k, (m, w)) in moments.iter().zip(start).enumerate() {
        controllers.push(Controller::new(k, *m).map_err(|e| format!("agent {k}: {e}"))?);
        if let Some(b) = bus.get_mut(k) {
            b.attitude = firmware::attitude(w).map_err(|e| format!("agent {k}: {e}"))?;
        }
    }
    let bodies: Vec<Inertia<f32>> = moments
        .iter()
        .map(|m| Inertia::try_from_principal(&Vector3::from(*m)))
        .collect::<Result<_, _>>()?;
    let h = 0.01_f32; // 100 Hz
    let before = firmware::disagreement(&bus);
    for tick in 0..1500_u16 {
        let t = f32::from(tick) * h;
        // Every controller reads the same broadcasts, then every body moves.
        let torques: Vec<Vector3<f32>> = controllers
            .iter()
            .zip(&bus)
            .map(|(c, own)| c.tick(own, &bus))
            .collect();
        for ((b, u), j) in bus.iter_mut().zip(&torques).zip(&bodies) {
            (b.attitude, b.omega) = rkmk4_step(&b.attitude, &b.omega, t, h, |_, _, w| {
                angular_acceleration(j, w, u)
            });
        }
    }
    let after = firmware::disagreement(&bus);
    println!(
        "largest angle between two agents: {before:.3} rad at t = 0, {after:.2e} rad at t = 15 s"
    );
    if after >= 1e-2 * before {
        return Err(format!("the ring did not synchronize: {after} rad left").into());
    }
    Ok(())
}
