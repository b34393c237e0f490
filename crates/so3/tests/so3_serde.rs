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
