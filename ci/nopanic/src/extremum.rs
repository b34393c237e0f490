//! The per-agent laws of `formation_extremum` under `#[no_panic]`: the seeking laws
//! (gradient, Newton, adaptive localization, planar and spatial source seeking, the
//! field adapter), the motion-camouflage laws (analytic and seeking), heading consensus
//! and the spatial vehicle, each in `f32` and `f64`.

use formation_extremum::Goal;
use formation_extremum::adaptive::{AdaptiveEstimate, AdaptiveSeeker, Measurement};
use formation_extremum::camouflage::{
    CamouflageChaser, CamouflageFilter, CamouflageSeeker, Robustness, SpatialCamouflageSeeker,
    Target,
};
use formation_extremum::dither::{Dither, Tone};
use formation_extremum::field::Quadratic;
use formation_extremum::gradient::{GradientEstimate, GradientSeeker};
use formation_extremum::newton::{NewtonEstimate, NewtonSeeker};
use formation_extremum::sensing::{Sensed, SensingLaw};
use formation_extremum::spatial::{SpatialSourceSeeking, SpatialState, SpatialVehicle};
use formation_extremum::unicycle::{
    FormationCost, HeadingConsensus, SeekingFilters, SeekingMessage, SourceSeeking, UnicycleState,
};
use formation_law::{AgentLaw, Circle, Neighbor, Output, Plant};
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use no_panic::no_panic;

use crate::opaque;

macro_rules! wrappers {
    ($t:ty, $m:ident) => {
        mod $m {
            use super::*;

            #[no_panic]
            #[inline(never)]
            pub fn gradient(
                law: &GradientSeeker<$t, 2>,
                t: $t,
                own: &Vector2<$t>,
                y: &$t,
                e: &GradientEstimate<$t, 2>,
                n: &[Neighbor<$t, Vector2<$t>>],
            ) -> Output<Vector2<$t>, GradientEstimate<$t, 2>> {
                law.output(t, own, y, e, n)
            }

            #[no_panic]
            #[inline(never)]
            pub fn sensed(
                agent: &Sensed<GradientSeeker<$t, 2>, Quadratic<$t, 2>, 2>,
                t: $t,
                own: &Vector2<$t>,
                e: &GradientEstimate<$t, 2>,
                n: &[Neighbor<$t, Vector2<$t>>],
            ) -> Output<Vector2<$t>, GradientEstimate<$t, 2>> {
                agent.output(t, own, &(), e, n)
            }

            #[no_panic]
            #[inline(never)]
            pub fn newton(
                law: &NewtonSeeker<$t, 2>,
                t: $t,
                own: &Vector2<$t>,
                y: &$t,
                e: &NewtonEstimate<$t, 2>,
                n: &[Neighbor<$t, Vector2<$t>>],
            ) -> Output<Vector2<$t>, NewtonEstimate<$t, 2>> {
                law.output(t, own, y, e, n)
            }

            #[no_panic]
            #[inline(never)]
            pub fn newton_constrain(law: &NewtonSeeker<$t, 2>, e: &mut NewtonEstimate<$t, 2>) {
                law.constrain(e);
            }

            #[no_panic]
            #[inline(never)]
            pub fn adaptive(
                law: &AdaptiveSeeker<$t, 2>,
                t: $t,
                own: &Vector2<$t>,
                y: &$t,
                e: &AdaptiveEstimate<$t, 2>,
                n: &[Neighbor<$t, Vector2<$t>>],
            ) -> Output<Vector2<$t>, AdaptiveEstimate<$t, 2>> {
                law.output(t, own, y, e, n)
            }

            #[no_panic]
            #[inline(never)]
            pub fn source(
                law: &SourceSeeking<$t>,
                t: $t,
                own: &UnicycleState<$t>,
                y: &$t,
                e: &SeekingFilters<$t>,
                n: &[Neighbor<$t, SeekingMessage<$t, 2>>],
            ) -> Output<$t, SeekingFilters<$t>> {
                law.output(t, own, y, e, n)
            }

            #[no_panic]
            #[inline(never)]
            pub fn source_message(
                law: &SourceSeeking<$t>,
                own: &UnicycleState<$t>,
                y: &$t,
                e: &SeekingFilters<$t>,
            ) -> SeekingMessage<$t, 2> {
                law.broadcast_measured(own, y, e)
            }

            #[no_panic]
            #[inline(never)]
            pub fn spatial_source(
                law: &SpatialSourceSeeking<$t>,
                t: $t,
                own: &SpatialState<$t>,
                y: &$t,
                e: &SeekingFilters<$t>,
                n: &[Neighbor<$t, SeekingMessage<$t, 3>>],
            ) -> Output<Vector2<$t>, SeekingFilters<$t>> {
                law.output(t, own, y, e, n)
            }

            #[no_panic]
            #[inline(never)]
            pub fn chaser(
                law: &CamouflageChaser<$t>,
                t: $t,
                own: &UnicycleState<$t>,
                target: &Target<$t, 2>,
            ) -> Output<$t, ()> {
                law.output(t, own, target, &(), &[])
            }

            #[no_panic]
            #[inline(never)]
            pub fn camouflage_seeker(
                law: &CamouflageSeeker<$t>,
                t: $t,
                own: &UnicycleState<$t>,
                target: &Target<$t, 2>,
                e: &CamouflageFilter<$t>,
            ) -> Output<$t, CamouflageFilter<$t>> {
                law.output(t, own, target, e, &[])
            }

            #[no_panic]
            #[inline(never)]
            pub fn spatial_camouflage_seeker(
                law: &SpatialCamouflageSeeker<$t>,
                t: $t,
                own: &SpatialState<$t>,
                target: &Target<$t, 3>,
                e: &CamouflageFilter<$t>,
            ) -> Output<Vector2<$t>, CamouflageFilter<$t>> {
                law.output(t, own, target, e, &[])
            }

            #[no_panic]
            #[inline(never)]
            pub fn heading(
                law: &HeadingConsensus<$t>,
                own: &UnicycleState<$t>,
                n: &[Neighbor<$t, UnicycleState<$t>>],
            ) -> Output<$t, ()> {
                law.output(0.0, own, &(), &(), n)
            }

            #[no_panic]
            #[inline(never)]
            pub fn vehicle(
                plant: &SpatialVehicle<$t>,
                own: &SpatialState<$t>,
                turn: &Vector2<$t>,
            ) -> (Vector3<$t>, Vector3<$t>) {
                plant.derivative(0.0, own, turn)
            }

            /// Every wrapper once on opaque inputs; the sum of their outputs.
            pub fn drive() -> $t {
                let (Ok(a), Ok(b)) = (Tone::<$t>::sine(0.1, 50.0), Tone::<$t>::sine(0.1, 70.0))
                else {
                    return 0.0;
                };
                let Ok(dither) = Dither::try_new([Some(a), Some(b)]) else {
                    return 0.0;
                };
                let t: $t = opaque(0.3);
                let y: $t = opaque(0.7);
                let own = opaque(Vector2::new(0.2, -0.1));
                let heard = [Neighbor {
                    weight: 1.0,
                    message: Vector2::new(0.5, 0.5),
                }; 3];
                let n = opaque(&heard[..]);
                let mut acc: $t = 0.0;
                if let Ok(law) = GradientSeeker::builder(1.0, Goal::Maximize, dither)
                    .high_pass(1.0)
                    .low_pass(5.0)
                    .consensus(1.0)
                    .tracking(2.0)
                    .speed_limit(1.0)
                    .build()
                {
                    let law = opaque(law);
                    let e = opaque(law.initial_estimate(&own, y, &own));
                    acc += gradient(&law, t, &own, &y, &e, n).command.x;
                    let agent = opaque(Sensed::new(law, Quadratic::<$t, 2>::thesis_example()));
                    acc += sensed(&agent, t, &own, &e, n).command.y;
                }
                if let Ok(law) = NewtonSeeker::builder(0.5, Goal::Maximize, dither, 1.0, 2.0)
                    .high_pass(0.5)
                    .consensus(1.0)
                    .build()
                {
                    let law = opaque(law);
                    let mut e = opaque(law.initial_estimate(&own, y, &own, 0.5));
                    acc += newton(&law, t, &own, &y, &e, n).command.x;
                    newton_constrain(&law, &mut e);
                    acc += e.inverse.m11;
                }
                if let Ok(law) = AdaptiveSeeker::builder(
                    10.0,
                    1.0,
                    Vector2::repeat(1.0),
                    dither,
                    Measurement::Isotropic { curvature: -2.0 },
                )
                .consensus(1.0)
                .build()
                {
                    let law = opaque(law);
                    let e = opaque(law.initial_estimate(&own, y, &own));
                    acc += adaptive(&law, t, &own, &y, &e, n).command.x;
                }
                let pose: UnicycleState<$t> = opaque((own, Circle(0.4)));
                let messages = [Neighbor {
                    weight: 1.0,
                    message: SeekingMessage {
                        point: Vector2::new(1.0, 0.0),
                        innovation: 0.1,
                    },
                }; 2];
                if let Ok(law) = SourceSeeking::builder(1.0, 60.0, 20.0, 1.0)
                    .sensor_offset(0.1)
                    .damping(5.0)
                    .formation(FormationCost::Distance {
                        weight: 5.0,
                        distance: 1.0,
                    })
                    .turn_limit(100.0)
                    .build()
                {
                    let law = opaque(law);
                    let e = opaque(law.initial_estimate(&pose, y, &messages));
                    acc += source(&law, t, &pose, &y, &e, opaque(&messages[..])).command;
                    acc += source_message(&law, &pose, &y, &e).innovation;
                }
                let spatial: SpatialState<$t> =
                    opaque((Vector3::new(0.1, 0.2, 0.3), UnitQuaternion::identity()));
                let messages3 = [Neighbor {
                    weight: 1.0,
                    message: SeekingMessage {
                        point: Vector3::new(1.0, 0.0, 0.5),
                        innovation: 0.1,
                    },
                }; 2];
                if let Ok(law) = SpatialSourceSeeking::builder([1.0, 1.0], [60.0, 73.0], 20.0, 1.0)
                    .sensor_offset(0.1)
                    .formation(FormationCost::Offset {
                        weight: 5.0,
                        offset: Vector3::x(),
                    })
                    .build()
                {
                    let law = opaque(law);
                    let e = opaque(law.initial_estimate(&spatial, y, &messages3));
                    acc += spatial_source(&law, t, &spatial, &y, &e, opaque(&messages3[..]))
                        .command
                        .x;
                }
                let target = opaque(Target {
                    position: Vector2::new(3.0, 4.0),
                    velocity: Vector2::new(0.0, 0.1),
                });
                for robust in [
                    Robustness::None,
                    Robustness::Sign {
                        gain: 2.0,
                        bound: 1.0,
                    },
                    Robustness::Smooth {
                        bound: 1.0,
                        epsilon: 0.01,
                    },
                ] {
                    if let Ok(law) = CamouflageChaser::try_new(2.0, 0.2, 0.1, robust) {
                        acc += chaser(&opaque(law), t, &pose, &target).command;
                    }
                }
                if let Ok(law) = CamouflageSeeker::builder(0.3, 10.0, 60.0, 1.0, 0.2).build() {
                    let law = opaque(law);
                    let e = opaque(law.initial_estimate(&pose, &target));
                    acc += camouflage_seeker(&law, t, &pose, &target, &e).command;
                }
                let target3 = opaque(Target {
                    position: Vector3::new(3.0, 4.0, 1.0),
                    velocity: Vector3::new(0.0, 0.1, 0.0),
                });
                if let Ok(law) =
                    SpatialCamouflageSeeker::builder([0.1, 0.1], [20.0, 26.0], 800.0, 5.0, 0.2)
                        .build()
                {
                    let law = opaque(law);
                    let e = opaque(law.initial_estimate(&spatial, &target3));
                    acc += spatial_camouflage_seeker(&law, t, &spatial, &target3, &e)
                        .command
                        .y;
                }
                if let Ok(law) = HeadingConsensus::try_new(0.5, 1.0) {
                    let heard = [Neighbor {
                        weight: 1.0,
                        message: pose,
                    }; 2];
                    acc += heading(&opaque(law), &pose, opaque(&heard[..])).command;
                }
                if let Ok(plant) = SpatialVehicle::try_new(0.2) {
                    acc += vehicle(&opaque(plant), &spatial, &opaque(Vector2::new(0.1, 0.2)))
                        .0
                        .x;
                }
                acc
            }
        }
    };
}

wrappers!(f64, wide);
wrappers!(f32, narrow);

/// Runs every extremum wrapper in `f64` and `f32`; a finite sum.
pub fn drive() -> f64 {
    wide::drive() + f64::from(narrow::drive())
}
