//! How a sensing agent moves, validated: a path `p(t)` followed by the tracking law
//! `u = ṗ(t) + k (p(t) − θ)`, or the orbit law (a stable limit cycle).
//!
//! Started on its path (`θ(0) = p(0)`), an agent under the tracking law stays on it to
//! the integrator's accuracy; the feedback `k` only removes the integration drift.

use formation_so3::nalgebra::SVector;

use super::spec::MotionSpec;
use crate::scenario::Problems;

/// A path in ℝᴺ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Path<const N: usize> {
    Hold(SVector<f64, N>),
    Line {
        origin: SVector<f64, N>,
        direction: SVector<f64, N>,
        amplitude: f64,
        omega: f64,
        phase: f64,
    },
    Circle {
        centre: SVector<f64, N>,
        basis: [SVector<f64, N>; 2],
        radius: f64,
        omega: f64,
        phase: f64,
    },
}

impl<const N: usize> Path<N> {
    /// `p(t)` \[m\].
    pub(super) fn position(&self, t: f64) -> SVector<f64, N> {
        match self {
            Self::Hold(p) => *p,
            Self::Line {
                origin,
                direction,
                amplitude,
                omega,
                phase,
            } => origin + direction * (amplitude * (omega * t + phase).sin()),
            Self::Circle {
                centre,
                basis: [e1, e2],
                radius,
                omega,
                phase,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                centre + (e1 * c + e2 * s) * *radius
            }
        }
    }

    /// `ṗ(t)` \[m/s\].
    pub(super) fn velocity(&self, t: f64) -> SVector<f64, N> {
        match self {
            Self::Hold(_) => SVector::zeros(),
            Self::Line {
                direction,
                amplitude,
                omega,
                phase,
                ..
            } => direction * (amplitude * omega * (omega * t + phase).cos()),
            Self::Circle {
                basis: [e1, e2],
                radius,
                omega,
                phase,
                ..
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                (e2 * c - e1 * s) * (radius * omega)
            }
        }
    }
}

/// One agent's motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Motion<const N: usize> {
    /// The path `p` under `u = ṗ(t) + gain (p(t) − θ)`.
    Track { path: Path<N>, gain: f64 },
    /// The orbit law of [`MotionSpec::Orbit`].
    Orbit {
        centre: SVector<f64, N>,
        basis: [SVector<f64, N>; 2],
        radius: f64,
        omega: f64,
        gain: f64,
        start: SVector<f64, N>,
    },
}

impl<const N: usize> Motion<N> {
    /// Where the agent starts \[m\].
    pub(super) fn start(&self) -> SVector<f64, N> {
        match self {
            Self::Track { path, .. } => path.position(0.0),
            Self::Orbit { start, .. } => *start,
        }
    }

    /// The velocity command at time `t` at the position `theta` \[m/s\].
    #[inline]
    pub(super) fn velocity(&self, t: f64, theta: &SVector<f64, N>) -> SVector<f64, N> {
        match self {
            Self::Track { path, gain } => path.velocity(t) + (path.position(t) - theta) * *gain,
            Self::Orbit {
                centre,
                basis: [e1, e2],
                radius,
                omega,
                gain,
                ..
            } => {
                let d = theta - centre;
                let (a, b) = (e1.dot(&d), e2.dot(&d));
                let planar = e1 * a + e2 * b;
                let normal = d - planar;
                let radial = 1.0 - (a * a + b * b) / (radius * radius);
                (e2 * a - e1 * b) * *omega + planar * (gain * radial) - normal * *gain
            }
        }
    }
}

/// `values` as a point of ℝᴺ, or a problem at `path`.
pub(super) fn point<const N: usize>(
    v: &mut Problems,
    path: &str,
    values: &[f64],
) -> Option<SVector<f64, N>> {
    if values.len() == N && values.iter().all(|x| x.is_finite()) {
        Some(SVector::from_column_slice(values))
    } else {
        v.push(
            path,
            format!("{values:?}"),
            format!("{N} finite coordinates"),
        );
        None
    }
}

/// An orthonormal basis of the plane of a circle: the coordinate plane in ℝ², the plane
/// normal to `normal` (default `z`) in ℝ³.
fn plane<const N: usize>(
    v: &mut Problems,
    path: &str,
    normal: Option<&[f64]>,
) -> Option<[SVector<f64, N>; 2]> {
    if N == 2 {
        if let Some(n) = normal {
            v.push(
                path,
                format!("{n:?}"),
                "no normal for a circle in the plane",
            );
            return None;
        }
        let unit = |k: usize| SVector::<f64, N>::from_fn(|i, _| if i == k { 1.0 } else { 0.0 });
        return Some([unit(0), unit(1)]);
    }
    let n = point::<3>(v, path, normal.unwrap_or(&[0.0, 0.0, 1.0]))?;
    let Some(n) = n.try_normalize(1e-12) else {
        v.push(path, format!("{:?}", n.as_slice()), "a non-zero normal");
        return None;
    };
    let a = if n.x.abs() < 0.9 {
        SVector::<f64, 3>::x()
    } else {
        SVector::<f64, 3>::y()
    };
    let e1 = (a - n * n.dot(&a)).normalize();
    let e2 = n.cross(&e1);
    let lift = |e: SVector<f64, 3>| SVector::<f64, N>::from_iterator(e.iter().copied());
    Some([lift(e1), lift(e2)])
}

/// Validates one motion entry, keys under `path`.
#[allow(clippy::too_many_lines)] // one flat list of checks per kind reads best
pub(super) fn motion<const N: usize>(
    v: &mut Problems,
    path: &str,
    spec: &MotionSpec,
    tracking: f64,
) -> Option<Motion<N>> {
    let key = |k: &str| format!("{path}.{k}");
    let track = |p: Option<Path<N>>| {
        p.map(|path| Motion::Track {
            path,
            gain: tracking,
        })
    };
    match spec {
        MotionSpec::Hold { position } => {
            track(point(v, &key("position"), position).map(Path::Hold))
        }
        MotionSpec::Line {
            origin,
            direction,
            amplitude,
            omega,
            phase,
        } => {
            let origin = point(v, &key("origin"), origin);
            let direction = point::<N>(v, &key("direction"), direction).and_then(|d| {
                let unit = d.try_normalize(1e-12);
                if unit.is_none() {
                    v.push(
                        &key("direction"),
                        format!("{:?}", d.as_slice()),
                        "a non-zero direction",
                    );
                }
                unit
            });
            v.finite(&key("amplitude"), *amplitude, "a finite amplitude in m");
            v.finite(&key("omega"), *omega, "a finite frequency in rad/s");
            v.finite(&key("phase"), *phase, "a finite phase in rad");
            let (Some(origin), Some(direction)) = (origin, direction) else {
                return None;
            };
            track(Some(Path::Line {
                origin,
                direction,
                amplitude: *amplitude,
                omega: *omega,
                phase: *phase,
            }))
        }
        MotionSpec::Circle {
            centre,
            radius,
            omega,
            phase,
            normal,
        } => {
            let centre = point(v, &key("centre"), centre);
            let basis = plane(v, &key("normal"), normal.as_deref());
            v.positive(&key("radius"), *radius, "a positive radius in m");
            v.finite(&key("omega"), *omega, "a finite frequency in rad/s");
            v.finite(&key("phase"), *phase, "a finite phase in rad");
            let (Some(centre), Some(basis)) = (centre, basis) else {
                return None;
            };
            track(Some(Path::Circle {
                centre,
                basis,
                radius: *radius,
                omega: *omega,
                phase: *phase,
            }))
        }
        MotionSpec::Orbit {
            centre,
            radius,
            omega,
            gain,
            start,
            normal,
        } => {
            let centre = point(v, &key("centre"), centre);
            let start_at = point::<N>(v, &key("start"), start);
            let basis = plane(v, &key("normal"), normal.as_deref());
            v.positive(&key("radius"), *radius, "a positive radius in m");
            v.finite(&key("omega"), *omega, "a finite frequency in rad/s");
            v.positive(&key("gain"), *gain, "a positive gain in 1/s");
            let (Some(centre), Some(start_at), Some(basis)) = (centre, start_at, basis) else {
                return None;
            };
            if (start_at - centre).norm() == 0.0 {
                v.push(
                    &key("start"),
                    format!("{start:?}"),
                    "a start other than the centre",
                );
                return None;
            }
            Some(Motion::Orbit {
                centre,
                basis,
                radius: *radius,
                omega: *omega,
                gain: *gain,
                start: start_at,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use formation_so3::nalgebra::Vector2;

    #[test]
    fn path_velocities_are_the_derivatives_of_the_positions() {
        let mut v = Problems::default();
        let specs = [
            MotionSpec::Line {
                origin: vec![1.0, 2.0],
                direction: vec![3.0, 4.0],
                amplitude: 1.5,
                omega: 0.7,
                phase: 0.3,
            },
            MotionSpec::Circle {
                centre: vec![-1.0, 0.5],
                radius: 2.0,
                omega: -1.1,
                phase: 1.0,
                normal: None,
            },
        ];
        for s in &specs {
            let Some(Motion::Track { path, .. }) = motion::<2>(&mut v, "m", s, 1.0) else {
                panic!("{s:?} refused: {v:?}");
            };
            for t in [0.0, 0.4, 3.0] {
                let fd = (path.position(t + 1e-6) - path.position(t - 1e-6)) / 2e-6;
                assert!((fd - path.velocity(t)).norm() < 1e-8, "{s:?} at {t}");
            }
        }
    }

    #[test]
    fn the_orbit_law_runs_the_circle_at_its_rate() {
        let mut v = Problems::default();
        let spec = MotionSpec::Orbit {
            centre: vec![1.0, 1.0],
            radius: 2.0,
            omega: 0.5,
            gain: 1.0,
            start: vec![1.0, 3.0],
            normal: None,
        };
        let m = motion::<2>(&mut v, "m", &spec, 1.0).unwrap();
        let u = m.velocity(0.0, &Vector2::new(1.0, 3.0));
        // on the circle: tangential, ω r
        assert!((u - Vector2::new(-1.0, 0.0)).norm() < 1e-12, "{u}");
        // inside: pushed out; outside: pulled in
        let d = Vector2::new(1.0, 0.0);
        assert!(m.velocity(0.0, &(Vector2::new(1.0, 1.0) + d)).dot(&d) > 0.0);
        assert!(m.velocity(0.0, &(Vector2::new(1.0, 1.0) + d * 3.0)).dot(&d) < 0.0);
    }

    #[test]
    fn bad_motions_are_refused_naming_the_key() {
        let mut v = Problems::default();
        let spec = MotionSpec::Circle {
            centre: vec![0.0, 0.0, 0.0],
            radius: -1.0,
            omega: 1.0,
            phase: 0.0,
            normal: Some(vec![0.0, 0.0, 0.0]),
        };
        assert!(motion::<3>(&mut v, "agents.motion[2]", &spec, 1.0).is_none());
        let text = format!("{v:?}");
        assert!(text.contains("agents.motion[2].radius"), "{text}");
        assert!(text.contains("agents.motion[2].normal"), "{text}");
        let mut v = Problems::default();
        let line = MotionSpec::Line {
            origin: vec![0.0],
            direction: vec![0.0, 0.0],
            amplitude: 1.0,
            omega: 1.0,
            phase: 0.0,
        };
        assert!(motion::<2>(&mut v, "m", &line, 1.0).is_none());
        let text = format!("{v:?}");
        assert!(
            text.contains("m.origin") && text.contains("m.direction"),
            "{text}"
        );
    }
}
