//! Every per-agent law of `formation_extremum`, called once without std.

use formation_extremum::Goal;
use formation_extremum::adaptive::{AdaptiveSeeker, Measurement};
use formation_extremum::bessel::bessel_j01;
use formation_extremum::camouflage::{
    CamouflageChaser, CamouflageSeeker, Robustness, SpatialCamouflageSeeker, Target,
    camouflage_index,
};
use formation_extremum::dither::{Dither, Tone};
use formation_extremum::field::{Field, Gaussian, Quadratic, Sum};
use formation_extremum::gradient::GradientSeeker;
use formation_extremum::newton::NewtonSeeker;
use formation_extremum::sensing::{Sensed, SensingLaw};
use formation_extremum::spatial::{SpatialSourceSeeking, SpatialState, SpatialVehicle};
use formation_extremum::unicycle::{
    FormationCost, HeadingConsensus, SeekingMessage, SourceSeeking, UnicycleState,
};
use formation_law::nalgebra::{UnitQuaternion, Vector2, Vector3};
use formation_law::{AgentLaw, Circle, Neighbor, Plant, Real};

/// The seeking and camouflage laws at a state built from `x`; a checksum.
pub fn check<T: Real>(x: T) -> T {
    let lit = T::lit;
    let (Ok(a), Ok(b)) = (
        Tone::sine(lit(0.1), lit(50.0)),
        Tone::sine(lit(0.1), lit(70.0)),
    ) else {
        return T::zero();
    };
    let Ok(dither) = Dither::try_new([Some(a), Some(b)]) else {
        return T::zero();
    };
    let own = Vector2::new(x, -x);
    let heard = [Neighbor {
        weight: T::one(),
        message: Vector2::new(lit(0.5), x),
    }; 2];
    let field = Quadratic::<T, 2>::thesis_example();
    let y = field.value(&own);
    let mut acc = bessel_j01(x).0;
    if let Ok(g) = Gaussian::isotropic(T::one(), Vector2::zeros(), lit(0.5)) {
        acc += Sum(field, g).value(&own);
    }
    if let Ok(law) = GradientSeeker::builder(T::one(), Goal::Maximize, dither)
        .high_pass(T::one())
        .consensus(T::one())
        .build()
    {
        let e = law.initial_estimate(&own, y, &own);
        acc += law.output(x, &own, &y, &e, &heard).command.x;
        acc += Sensed::new(law, field)
            .output(x, &own, &(), &e, &heard)
            .command
            .y;
    }
    if let Ok(law) =
        NewtonSeeker::builder(lit(0.5), Goal::Maximize, dither, T::one(), lit(2.0)).build()
    {
        let mut e = law.initial_estimate(&own, y, &own, lit(0.5));
        acc += law.output(x, &own, &y, &e, &heard).command.x;
        law.constrain(&mut e);
    }
    if let Ok(law) = AdaptiveSeeker::builder(
        lit(10.0),
        T::one(),
        Vector2::repeat(T::one()),
        dither,
        Measurement::SquaredDistance,
    )
    .build()
    {
        let e = law.initial_estimate(&own, y, &own);
        acc += law.output(x, &own, &y, &e, &heard).command.x;
    }
    let pose: UnicycleState<T> = (own, Circle(x));
    let messages = [Neighbor {
        weight: T::one(),
        message: SeekingMessage {
            point: Vector2::new(T::one(), x),
            innovation: lit(0.1),
        },
    }; 2];
    if let Ok(law) = SourceSeeking::builder(T::one(), lit(60.0), lit(20.0), T::one())
        .sensor_offset(lit(0.1))
        .formation(FormationCost::Distance {
            weight: lit(5.0),
            distance: T::one(),
        })
        .build()
    {
        let e = law.initial_estimate(&pose, y, &messages);
        acc += law.output(x, &pose, &y, &e, &messages).command;
        acc += law.broadcast_measured(&pose, &y, &e).innovation;
    }
    let spatial: SpatialState<T> = (Vector3::new(x, x, x), UnitQuaternion::identity());
    if let Ok(law) =
        SpatialSourceSeeking::builder([T::one(); 2], [lit(60.0), lit(73.0)], lit(20.0), T::one())
            .build()
    {
        let e = law.initial_estimate(&spatial, y, &[]);
        acc += law.output(x, &spatial, &y, &e, &[]).command.x;
    }
    if let Ok(plant) = SpatialVehicle::try_new(lit(0.2)) {
        acc += plant.derivative(x, &spatial, &Vector2::new(x, x)).0.x;
    }
    let target = Target {
        position: Vector2::new(lit(3.0), lit(4.0)),
        velocity: Vector2::new(T::zero(), lit(0.1)),
    };
    if let Ok(law) = CamouflageChaser::try_new(
        lit(2.0),
        lit(0.2),
        lit(0.1),
        Robustness::Smooth {
            bound: T::one(),
            epsilon: lit(0.01),
        },
    ) {
        acc += law.output(x, &pose, &target, &(), &[]).command;
    }
    if let Ok(law) =
        CamouflageSeeker::builder(lit(0.3), lit(10.0), lit(60.0), T::one(), lit(0.2)).build()
    {
        let e = law.initial_estimate(&pose, &target);
        acc += law.output(x, &pose, &target, &e, &[]).command;
    }
    let target3 = Target {
        position: Vector3::new(lit(3.0), lit(4.0), x),
        velocity: Vector3::new(T::zero(), lit(0.1), T::zero()),
    };
    if let Ok(law) = SpatialCamouflageSeeker::builder(
        [lit(0.1); 2],
        [lit(20.0), lit(26.0)],
        lit(800.0),
        lit(5.0),
        lit(0.2),
    )
    .build()
    {
        let e = law.initial_estimate(&spatial, &target3);
        acc += law.output(x, &spatial, &target3, &e, &[]).command.x;
    }
    if let Ok(m) = camouflage_index(&own, &Vector2::new(x, T::one())) {
        acc += m.index;
    }
    if let Ok(law) = HeadingConsensus::try_new(lit(0.5), T::one()) {
        acc += law
            .output(
                x,
                &pose,
                &(),
                &(),
                &[Neighbor {
                    weight: T::one(),
                    message: pose,
                }],
            )
            .command;
    }
    acc
}
