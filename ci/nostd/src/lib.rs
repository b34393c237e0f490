//! Links the core crates into a `#![no_std]` static library, as firmware would.
#![no_std]

use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error, trace_error};
use formation_so3::nalgebra::Vector3;
use formation_so3::{SO3, hat, vee};

/// Exercises the geometry in `f32` and returns a checksum, so nothing is optimized away.
#[unsafe(no_mangle)]
pub extern "C" fn formation_nostd_check_f32(x: f32, y: f32, z: f32) -> f32 {
    let w = Vector3::new(x, y, z);
    let r = SO3::exp(&w);
    let e = half_angle_error(&SO3::identity(), &r, &w, &w, AntipodalPolicy::Printed);
    let t = trace_error(&SO3::identity(), &r, &w, &w);
    r.log().norm() + vee(&hat(&w)).norm() + e.value + t.value + r.quaternion().w
}

/// The same in `f64`.
#[unsafe(no_mangle)]
pub extern "C" fn formation_nostd_check_f64(x: f64, y: f64, z: f64) -> f64 {
    let w = Vector3::new(x, y, z);
    let r = SO3::exp(&w);
    let e = half_angle_error(&SO3::identity(), &r, &w, &w, AntipodalPolicy::Printed);
    let t = trace_error(&SO3::identity(), &r, &w, &w);
    r.log().norm() + vee(&hat(&w)).norm() + e.value + t.value + r.quaternion().w
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
