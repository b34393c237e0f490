//! The consensus laws of `formation_consensus` (linear consensus of single integrators)
//! through `AgentLaw::output`, in `f32` and `f64`.

use formation_consensus::linear::LinearConsensus;
use formation_law::{AgentLaw, Neighbor, Output};
use nalgebra::Vector3;
use no_panic::no_panic;

macro_rules! linear {
    ($name:ident, $t:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $name(
            law: &LinearConsensus<$t, 3>,
            own: &Vector3<$t>,
            n: &[Neighbor<$t, Vector3<$t>>],
        ) -> Output<Vector3<$t>, ()> {
            law.output(0.0, own, &(), &(), n)
        }
    };
}

linear!(linear_f64, f64);
linear!(linear_f32, f32);

/// Runs the wrappers on agents in consensus (zero commands); the sum of the commands.
pub fn drive() -> f64 {
    let mut acc = 0.0;
    if let Ok(law) = LinearConsensus::<f64, 3>::try_new(2.0) {
        let own = super::opaque(Vector3::new(1.0, 2.0, 3.0));
        let n = [Neighbor {
            weight: 1.0,
            message: own,
        }; 3];
        acc += linear_f64(&super::opaque(law), &own, super::opaque(&n[..]))
            .command
            .norm();
    }
    if let Ok(law) = LinearConsensus::<f32, 3>::try_new(2.0) {
        let own = super::opaque(Vector3::new(1.0, 2.0, 3.0));
        let n = [Neighbor {
            weight: 1.0,
            message: own,
        }; 3];
        acc += f64::from(
            linear_f32(&super::opaque(law), &own, super::opaque(&n[..]))
                .command
                .norm(),
        );
    }
    acc
}
