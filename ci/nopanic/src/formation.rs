//! The Chapter 5 per-agent laws of `formation_consensus`: the consensus law (5.7) of
//! linear agents, the centre-and-offset formation law (5.43)/(5.65) and the
//! balanced-graph formation law (5.76) under both inertia models, with the plants they
//! drive (`LtiAgent`, `LagrangianAgent`), in `f32` and `f64`.

use formation_consensus::formation::Reference;
use formation_consensus::formation::balanced::{BalancedFormation, BalancedGains};
use formation_consensus::formation::centre::{CentreFormation, CentreGains};
use formation_consensus::formation::lagrangian::{
    ConstantInertia, LagrangianAgent, LagrangianState, PeriodicInertia,
};
use formation_consensus::lti::LtiAgent;
use formation_consensus::lti_consensus::LtiConsensus;
use formation_law::{AgentLaw, Neighbor, Output, Plant};
use nalgebra::{Matrix1x3, Matrix3, SVector, Vector1, Vector3};
use no_panic::no_panic;

fn opaque<T>(x: T) -> T {
    core::hint::black_box(x)
}

macro_rules! lti {
    ($law:ident, $plant:ident, $t:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $law(
            law: &LtiConsensus<$t, 3, 1>,
            own: &SVector<$t, 3>,
            n: &[Neighbor<$t, SVector<$t, 3>>],
        ) -> Output<Vector1<$t>, ()> {
            law.output(0.0, own, &(), &(), n)
        }

        #[no_panic]
        #[inline(never)]
        fn $plant(
            plant: &LtiAgent<$t, impl Fn(&SVector<$t, 3>) -> Vector1<$t>, 3, 1, 1, 1>,
            x: &SVector<$t, 3>,
            input: &(Vector1<$t>, Vector1<$t>),
        ) -> SVector<$t, 3> {
            plant.derivative(0.0, x, input)
        }
    };
}
lti!(lti_consensus_f64, lti_agent_f64, f64);
lti!(lti_consensus_f32, lti_agent_f32, f32);

macro_rules! formation {
    ($name:ident, $law:ident, $model:ident, $t:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $name(
            law: &$law<$t, $model<$t>>,
            own: &LagrangianState<$t>,
            reference: &Reference<$t>,
            n: &[Neighbor<$t, LagrangianState<$t>>],
        ) -> Output<Vector3<$t>, ()> {
            law.output(0.0, own, reference, &(), n)
        }
    };
}
formation!(centre_constant_f64, CentreFormation, ConstantInertia, f64);
formation!(centre_constant_f32, CentreFormation, ConstantInertia, f32);
formation!(centre_periodic_f64, CentreFormation, PeriodicInertia, f64);
formation!(centre_periodic_f32, CentreFormation, PeriodicInertia, f32);
formation!(
    balanced_constant_f64,
    BalancedFormation,
    ConstantInertia,
    f64
);
formation!(
    balanced_constant_f32,
    BalancedFormation,
    ConstantInertia,
    f32
);
formation!(
    balanced_periodic_f64,
    BalancedFormation,
    PeriodicInertia,
    f64
);
formation!(
    balanced_periodic_f32,
    BalancedFormation,
    PeriodicInertia,
    f32
);

macro_rules! lagrangian {
    ($name:ident, $model:ident, $t:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $name(
            plant: &LagrangianAgent<$model<$t>>,
            x: &LagrangianState<$t>,
            f: &Vector3<$t>,
        ) -> LagrangianState<$t> {
            plant.derivative(0.0, x, f)
        }
    };
}
lagrangian!(lagrangian_constant_f64, ConstantInertia, f64);
lagrangian!(lagrangian_constant_f32, ConstantInertia, f32);
lagrangian!(lagrangian_periodic_f64, PeriodicInertia, f64);
lagrangian!(lagrangian_periodic_f32, PeriodicInertia, f32);

fn zero_f64(_: &SVector<f64, 3>) -> Vector1<f64> {
    Vector1::zeros()
}

fn zero_f32(_: &SVector<f32, 3>) -> Vector1<f32> {
    Vector1::zeros()
}

/// Runs every wrapper of type `$t` on opaque inputs; a checksum. The LTI plant's
/// nonlinearity is a function item (a function pointer would hide its body from the
/// proof).
macro_rules! drive_width {
    ($t:ty, $zero:ident, $lti:ident, $lti_plant:ident,
     $cc:ident, $cp:ident, $bc:ident, $bp:ident, $lc:ident, $lp:ident) => {{
        let mut acc: $t = 0.0;
        let (Ok(law), Ok(plant)) = (
            LtiConsensus::<$t, 3, 1>::try_new(
                Matrix1x3::new(-1.0, -2.0, -1.5),
                Matrix3::identity(),
            ),
            LtiAgent::try_new(
                Matrix3::identity(),
                SVector::<$t, 3>::z(),
                SVector::<$t, 3>::z(),
                SVector::<$t, 3>::y(),
                $zero,
            ),
        ) else {
            return 1.0;
        };
        let x: SVector<$t, 3> = opaque(SVector::zeros());
        let msgs = [Neighbor {
            weight: 1.0,
            message: x,
        }; 3];
        acc += $lti(&opaque(law), &x, opaque(&msgs[..])).command.x;
        acc += $lti_plant(
            &opaque(plant),
            &x,
            &opaque((Vector1::zeros(), Vector1::zeros())),
        )
        .x;

        let (Ok(cg), Ok(bg), Ok(constant), Ok(periodic)) = (
            CentreGains::<$t>::try_new(1.0, 2.0, 1.0, 2.0, 0.1),
            BalancedGains::<$t>::try_new(1.0, 1.0, 0.3, 0.3, 0.1),
            ConstantInertia::<$t>::try_new(1.0, 0.1),
            PeriodicInertia::<$t>::try_new(1.0, 0.2, 0.1),
        ) else {
            return 1.0;
        };
        let (Ok(c1), Ok(c2), Ok(b1), Ok(b2)) = (
            CentreFormation::try_new(cg, constant, Vector3::zeros()),
            CentreFormation::try_new(cg, periodic, Vector3::zeros()),
            BalancedFormation::try_new(bg, constant, Vector3::zeros()),
            BalancedFormation::try_new(bg, periodic, Vector3::zeros()),
        ) else {
            return 1.0;
        };
        let own: LagrangianState<$t> = opaque((Vector3::zeros(), Vector3::zeros()));
        let reference: Reference<$t> = opaque(Reference::default());
        let heard = [Neighbor {
            weight: 1.0,
            message: own,
        }; 3];
        let n = opaque(&heard[..]);
        acc += $cc(&opaque(c1), &own, &reference, n).command.x;
        acc += $cp(&opaque(c2), &own, &reference, n).command.x;
        acc += $bc(&opaque(b1), &own, &reference, n).command.x;
        acc += $bp(&opaque(b2), &own, &reference, n).command.x;
        acc += $lc(
            &opaque(LagrangianAgent { model: constant }),
            &own,
            &Vector3::zeros(),
        )
        .1
        .x;
        acc += $lp(
            &opaque(LagrangianAgent { model: periodic }),
            &own,
            &Vector3::zeros(),
        )
        .1
        .x;
        acc
    }};
}

fn drive_f64() -> f64 {
    drive_width!(
        f64,
        zero_f64,
        lti_consensus_f64,
        lti_agent_f64,
        centre_constant_f64,
        centre_periodic_f64,
        balanced_constant_f64,
        balanced_periodic_f64,
        lagrangian_constant_f64,
        lagrangian_periodic_f64
    )
}

fn drive_f32() -> f32 {
    drive_width!(
        f32,
        zero_f32,
        lti_consensus_f32,
        lti_agent_f32,
        centre_constant_f32,
        centre_periodic_f32,
        balanced_constant_f32,
        balanced_periodic_f32,
        lagrangian_constant_f32,
        lagrangian_periodic_f32
    )
}

/// Calls every wrapper in `f64` and `f32` at rest on a reference at rest: every command
/// and every derivative is zero, so the checksum is 0.
pub fn drive() -> f64 {
    drive_f64() + f64::from(drive_f32())
}
