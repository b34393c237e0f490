//! The Chapter 5 laws of `formation_consensus`: the consensus law (5.7) of linear agents,
//! the centre-and-offset formation law (5.43)/(5.65) and the balanced-graph law (5.76)
//! under both inertia models, and the plants they drive.

use formation_so3::nalgebra::{Matrix3, Vector3};

/// The Chapter 5 laws and plants at the state `w` (positions) against neighbours at
/// `−w`; a checksum.
pub fn check<T: formation_law::Real>(w: Vector3<T>) -> T {
    use formation_consensus::formation::Reference;
    use formation_consensus::formation::balanced::{BalancedFormation, BalancedGains};
    use formation_consensus::formation::centre::{CentreFormation, CentreGains};
    use formation_consensus::formation::lagrangian::{
        ConstantInertia, LagrangianAgent, PeriodicInertia,
    };
    use formation_consensus::lti::LtiAgent;
    use formation_consensus::lti_consensus::LtiConsensus;
    use formation_law::{AgentLaw, Neighbor as LawNeighbor, Plant};
    use formation_so3::nalgebra::{Matrix1x3, Vector1};

    let lit = |x: f64| <T as formation_law::Real>::lit(x);
    let mut acc = T::zero();
    let (Ok(law), Ok(plant)) = (
        LtiConsensus::<T, 3, 1>::try_new(
            Matrix1x3::new(lit(-1.0), lit(-2.0), lit(-1.5)),
            Matrix3::identity(),
        ),
        LtiAgent::try_new(
            Matrix3::identity(),
            Vector3::z(),
            Vector3::z(),
            Vector3::y(),
            |x: &Vector3<T>| Vector1::new(x.x.sin()),
        ),
    ) else {
        return T::zero();
    };
    let heard = [LawNeighbor {
        weight: T::one(),
        message: -w,
    }; 2];
    let u = law.output(T::zero(), &w, &(), &(), &heard).command;
    acc += u.x
        + plant
            .derivative(T::zero(), &w, &(u, Vector1::zeros()))
            .norm();

    let (Ok(cg), Ok(bg), Ok(constant), Ok(periodic)) = (
        CentreGains::try_new(lit(1.0), lit(2.0), lit(1.0), lit(2.0), lit(0.1)),
        BalancedGains::try_new(lit(1.0), lit(1.0), lit(0.3), lit(0.3), lit(0.1)),
        ConstantInertia::try_new(lit(1.0), lit(0.1)),
        PeriodicInertia::try_new(lit(1.0), lit(0.2), lit(0.1)),
    ) else {
        return T::zero();
    };
    let own = (w, -w);
    let reference = Reference {
        position: w * lit(0.5),
        velocity: w,
        acceleration: Vector3::zeros(),
    };
    let heard = [LawNeighbor {
        weight: T::one(),
        message: (-w, w),
    }; 2];
    if let (Ok(c1), Ok(c2), Ok(b1), Ok(b2)) = (
        CentreFormation::try_new(cg, constant, w),
        CentreFormation::try_new(cg, periodic, w),
        BalancedFormation::try_new(bg, constant, w),
        BalancedFormation::try_new(bg, periodic, w),
    ) {
        acc += c1
            .output(T::zero(), &own, &reference, &(), &heard)
            .command
            .norm();
        acc += c2
            .output(T::zero(), &own, &reference, &(), &heard)
            .command
            .norm();
        acc += b1
            .output(T::zero(), &own, &reference, &(), &heard)
            .command
            .norm();
        acc += b2
            .output(T::zero(), &own, &reference, &(), &heard)
            .command
            .norm();
    }
    acc += LagrangianAgent { model: constant }
        .derivative(T::zero(), &own, &w)
        .1
        .norm();
    acc += LagrangianAgent { model: periodic }
        .derivative(T::zero(), &own, &w)
        .1
        .norm();
    acc
}
