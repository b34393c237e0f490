//! The kind-specific sections of a scenario, read from its text with the kinds' own
//! public types: what a test needs to know of a scenario besides its built kind (gains,
//! inertias, the tracking law's parameters).
#![allow(dead_code, clippy::unwrap_used)]

use formation_sim::Scenario;
use formation_sim::kinds::disturbance::DisturbanceSpec;
use formation_sim::kinds::rigid_body::{RigidBodyAgents, SyncSpec};
use formation_sim::kinds::tracking::{TimeVaryingInertiaAgents, TrackingSpec};
use formation_so3::nalgebra::Matrix3;
use serde::Deserialize;

/// The sections of a scenario of the kind `rigid_body`.
#[derive(Debug, Deserialize)]
pub struct RigidBody {
    agents: RigidAgents,
    /// `[law]`.
    pub law: SyncSpec,
    /// `[disturbance]`.
    #[serde(default)]
    pub disturbance: DisturbanceSpec,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum RigidAgents {
    RigidBody(RigidBodyAgents),
}

impl RigidBody {
    /// The sections of `scenario`.
    pub fn of(scenario: &Scenario) -> Self {
        toml::from_str(scenario.text()).unwrap()
    }

    /// `[agents]`.
    pub fn agents(&self) -> &RigidBodyAgents {
        let RigidAgents::RigidBody(a) = &self.agents;
        a
    }

    /// Agent `k`'s inertia `J` under the scenario's seed.
    pub fn inertia(&self, scenario: &Scenario, k: u32) -> Matrix3<f64> {
        self.agents().inertia.of(scenario.seed, k)
    }
}

/// The sections of a scenario of the kind `time_varying_inertia`.
#[derive(Debug, Deserialize)]
pub struct Tracking {
    agents: TrackingAgents,
    law: TrackingLaw,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum TrackingAgents {
    TimeVaryingInertia(TimeVaryingInertiaAgents),
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum TrackingLaw {
    GeometricTracking(TrackingSpec),
}

impl Tracking {
    /// The sections of `scenario`.
    pub fn of(scenario: &Scenario) -> Self {
        toml::from_str(scenario.text()).unwrap()
    }

    /// `[agents]`.
    pub fn agents(&self) -> &TimeVaryingInertiaAgents {
        let TrackingAgents::TimeVaryingInertia(a) = &self.agents;
        a
    }

    /// `[law]`.
    pub fn law(&self) -> &TrackingSpec {
        let TrackingLaw::GeometricTracking(l) = &self.law;
        l
    }
}
