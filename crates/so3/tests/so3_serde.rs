//! With the `serde` feature, `SO3` serializes as its matrix and deserializes through
//! `SO3::try_from_matrix`: a matrix that is not a rotation is rejected on input.
#![cfg(feature = "serde")]

use formation_so3::SO3;
use formation_so3::nalgebra::{Matrix3, Vector3};

#[test]
fn so3_round_trips_through_json_as_its_matrix() {
    let r = SO3::exp(&Vector3::new(0.3, -2.0, 1.0_f64));
    let json = serde_json::to_string(&r).unwrap();
    let m: Matrix3<f64> = serde_json::from_str(&json).unwrap();
    assert_eq!(&m, r.matrix());
    let back: SO3<f64> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, r);
}

#[test]
fn deserializing_a_non_rotation_is_an_error() {
    let scaled = serde_json::to_string(&(Matrix3::<f64>::identity() * 2.0)).unwrap();
    let err = serde_json::from_str::<SO3<f64>>(&scaled).unwrap_err();
    assert!(err.to_string().contains("not orthogonal"), "{err}");
    let reflection =
        serde_json::to_string(&Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0_f64))).unwrap();
    assert!(serde_json::from_str::<SO3<f64>>(&reflection).is_err());
}

#[test]
fn tracking_arrays_of_any_length_round_trip_and_check_their_length() {
    use formation_so3::tracking::{InertiaSignals, PerTerm};

    let signals = InertiaSignals::<f64, 3> {
        psi: [1.0, -2.5, 3.0],
        psi_dot: [0.0, 0.25, -1.0],
    };
    let json = serde_json::to_string(&signals).unwrap();
    assert_eq!(json, r#"{"psi":[1.0,-2.5,3.0],"psi_dot":[0.0,0.25,-1.0]}"#);
    let back: InertiaSignals<f64, 3> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, signals);

    // Longer than serde's built-in array impls, with matrix elements.
    let estimates = PerTerm::<Matrix3<f32>, 40>::splat(Matrix3::identity() * 2.0);
    let json = serde_json::to_string(&estimates).unwrap();
    let back: PerTerm<Matrix3<f32>, 40> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, estimates);

    let empty = InertiaSignals::<f64, 0> {
        psi: [],
        psi_dot: [],
    };
    let json = serde_json::to_string(&empty).unwrap();
    assert_eq!(
        serde_json::from_str::<InertiaSignals<f64, 0>>(&json).unwrap(),
        empty
    );

    let short = r#"{"psi":[1.0,2.0],"psi_dot":[0.0,0.0,0.0]}"#;
    let long = r#"{"psi":[1.0,2.0,3.0,4.0],"psi_dot":[0.0,0.0,0.0]}"#;
    let not_empty = r#"{"psi":[1.0],"psi_dot":[]}"#;
    assert!(serde_json::from_str::<InertiaSignals<f64, 3>>(short).is_err());
    assert!(serde_json::from_str::<InertiaSignals<f64, 3>>(long).is_err());
    assert!(serde_json::from_str::<InertiaSignals<f64, 0>>(not_empty).is_err());
}
