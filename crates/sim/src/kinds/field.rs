//! The `[field]` section the seeking kinds share: the scalar field their sensors read.
//!
//! ```toml
//! [field]                 # z = 1 − (x−1)² − 1.2 (y−1)², the field of Section 4.5
//! kind = "quadratic"      # f* + ½ (p − p*)ᵀ H (p − p*)
//! value = 1.0             # f*
//! centre = [1.0, 1.0]     # p* [m]
//! hessian = [[-2.0, 0.0], [0.0, -2.4]]
//! ```
//! The other kinds of field:
//! ```toml
//! [field]                 # A exp(−½ (p − c)ᵀ Σ⁻¹ (p − c))
//! kind = "gaussian"
//! amplitude = 2.0
//! centre = [0.0, 0.0]
//! width = 0.5             # σ [m]: Σ = σ² I; or covariance = [[…], […]]
//!
//! [field]                 # values on a regular grid, interpolated multilinearly
//! kind = "grid"
//! lower = [-2.0, -2.0]
//! upper = [2.0, 2.0]
//! values = [[0.0, 0.1, 0.0], [0.1, 1.0, 0.1], [0.0, 0.1, 0.0]]   # values[i][j] = f(xᵢ, yⱼ)
//!
//! [field]                 # a sum of any of these
//! kind = "sum"
//! terms = [
//!     { kind = "gaussian", amplitude = 1.0, centre = [1.0, 1.0], width = 0.5 },
//!     { kind = "gaussian", amplitude = 0.6, centre = [-1.0, 0.5], width = 0.8 },
//! ]
//! ```
//! A grid's values nest one array per axis, the first axis outermost (its points from
//! `lower` to `upper`, evenly spaced, at least two per axis); outside its box the field
//! is NaN, which the seeking laws treat as a dropout. The dimension (2 or 3) is the
//! kind's; every vector and matrix must have it.

use std::sync::Arc;

use formation_extremum::Goal;
use formation_extremum::field::{Field, Gaussian, Grid, Quadratic};
use formation_so3::nalgebra::{SMatrix, SVector};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::scenario::Problems;

/// A `[field]` section as written.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FieldSpec {
    /// `f* + ½ (p − p*)ᵀ H (p − p*)` with a symmetric Hessian `H`.
    Quadratic {
        /// `f*`, the value at the centre (default 0).
        #[serde(default)]
        value: f64,
        /// `p*` \[m\].
        centre: Vec<f64>,
        /// `H`, row by row \[1/m²\].
        hessian: Vec<Vec<f64>>,
    },
    /// The plume `A exp(−½ (p − c)ᵀ Σ⁻¹ (p − c))`.
    Gaussian {
        /// `A` (negative for a sink).
        amplitude: f64,
        /// `c` \[m\].
        centre: Vec<f64>,
        /// `σ` \[m\] of `Σ = σ² I` (give this or `covariance`).
        #[serde(default)]
        width: Option<f64>,
        /// `Σ`, row by row \[m²\], symmetric positive definite.
        #[serde(default)]
        covariance: Option<Vec<Vec<f64>>>,
    },
    /// Values on a regular grid over the box `[lower, upper]`.
    Grid {
        /// The box's lower corner \[m\].
        lower: Vec<f64>,
        /// The box's upper corner \[m\].
        upper: Vec<f64>,
        /// Nested arrays, one level per axis, the first axis outermost.
        values: Nested,
    },
    /// The sum of its terms.
    Sum {
        /// The terms (at least one).
        terms: Vec<FieldSpec>,
    },
}

/// Nested arrays of numbers (a grid's values).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(untagged)]
pub enum Nested {
    /// A value.
    Number(f64),
    /// One level of arrays.
    List(Vec<Nested>),
}

impl Nested {
    /// The shape (the lengths per level, along the first elements) and the values in
    /// order, or what is wrong.
    fn flatten(&self, dim: usize) -> Result<(Vec<usize>, Vec<f64>), String> {
        let mut shape = Vec::new();
        let mut level = self;
        while let Self::List(items) = level {
            shape.push(items.len());
            match items.first() {
                Some(first) => level = first,
                None => break,
            }
        }
        if shape.len() != dim {
            return Err(format!(
                "{dim} levels of nested arrays (one per axis), found {}",
                shape.len()
            ));
        }
        let mut out = Vec::new();
        self.collect(&shape, &mut out)?;
        Ok((shape, out))
    }

    fn collect(&self, shape: &[usize], out: &mut Vec<f64>) -> Result<(), String> {
        match (self, shape.split_first()) {
            (Self::Number(x), None) => {
                out.push(*x);
                Ok(())
            }
            (Self::List(items), Some((n, rest))) if items.len() == *n => {
                items.iter().try_for_each(|i| i.collect(rest, out))
            }
            _ => Err(format!(
                "rectangular nested arrays of shape {shape:?} at every level"
            )),
        }
    }
}

/// A built field in `ℝᴺ`.
#[derive(Clone, Debug, PartialEq)]
pub enum SimField<const N: usize> {
    /// A quadratic.
    Quadratic(Quadratic<f64, N>),
    /// A Gaussian plume.
    Gaussian(Gaussian<f64, N>),
    /// A sampled grid.
    Grid(Grid<f64, N, Arc<[f64]>>),
    /// A sum.
    Sum(Arc<[SimField<N>]>),
}

impl<const N: usize> Field<f64, N> for SimField<N> {
    #[inline]
    fn value(&self, point: &SVector<f64, N>) -> f64 {
        match self {
            Self::Quadratic(f) => f.value(point),
            Self::Gaussian(f) => f.value(point),
            Self::Grid(f) => f.value(point),
            Self::Sum(terms) => terms.iter().map(|f| f.value(point)).sum(),
        }
    }
}

fn vector<const N: usize>(v: &[f64]) -> Result<SVector<f64, N>, (String, String)> {
    if v.len() == N && v.iter().all(|x| x.is_finite()) {
        Ok(SVector::from_iterator(v.iter().copied()))
    } else {
        Err((
            format!("{v:?}"),
            format!("{N} finite coordinates (the kind's dimension)"),
        ))
    }
}

fn matrix<const N: usize>(m: &[Vec<f64>]) -> Result<SMatrix<f64, N, N>, (String, String)> {
    if m.len() == N
        && m.iter()
            .all(|r| r.len() == N && r.iter().all(|x| x.is_finite()))
    {
        Ok(SMatrix::from_row_iterator(m.iter().flatten().copied()))
    } else {
        Err((
            format!("{m:?}"),
            format!("a finite {N}×{N} matrix, row by row"),
        ))
    }
}

impl FieldSpec {
    /// Checks the section for fields in `ℝᴺ`, keys under `path`.
    pub fn validate<const N: usize>(&self, v: &mut Problems, path: &str) {
        if let Err((key, value, expected)) = self.build::<N>(path) {
            v.push(&key, value, expected);
        }
    }

    /// The field in `ℝᴺ`.
    ///
    /// # Errors
    /// `(key path, value, what was expected)` of the first problem.
    pub fn build<const N: usize>(
        &self,
        path: &str,
    ) -> Result<SimField<N>, (String, String, String)> {
        let at = |key: &str, (value, expected): (String, String)| {
            (format!("{path}.{key}"), value, expected)
        };
        match self {
            Self::Quadratic {
                value,
                centre,
                hessian,
            } => {
                let c = vector::<N>(centre).map_err(|e| at("centre", e))?;
                let h = matrix::<N>(hessian).map_err(|e| at("hessian", e))?;
                Quadratic::try_new(*value, c, h)
                    .map(SimField::Quadratic)
                    .map_err(|e| {
                        let key = match e {
                            formation_extremum::field::FieldError::NotSymmetric { .. } => "hessian",
                            _ => "value",
                        };
                        at(key, (format!("{value}"), e.to_string()))
                    })
            }
            Self::Gaussian {
                amplitude,
                centre,
                width,
                covariance,
            } => {
                let c = vector::<N>(centre).map_err(|e| at("centre", e))?;
                let g = match (width, covariance) {
                    (Some(w), None) => Gaussian::isotropic(*amplitude, c, *w)
                        .map_err(|e| at("width", (format!("{w}"), e.to_string()))),
                    (None, Some(s)) => {
                        let s = matrix::<N>(s).map_err(|e| at("covariance", e))?;
                        Gaussian::try_new(*amplitude, c, s)
                            .map_err(|e| at("covariance", ("…".to_owned(), e.to_string())))
                    }
                    _ => Err(at(
                        "width",
                        (
                            format!("{width:?}"),
                            "either `width` or `covariance`, not both".to_owned(),
                        ),
                    )),
                }?;
                if amplitude.is_finite() {
                    Ok(SimField::Gaussian(g))
                } else {
                    Err(at(
                        "amplitude",
                        (format!("{amplitude}"), "a finite amplitude".to_owned()),
                    ))
                }
            }
            Self::Grid {
                lower,
                upper,
                values,
            } => {
                let l = vector::<N>(lower).map_err(|e| at("lower", e))?;
                let u = vector::<N>(upper).map_err(|e| at("upper", e))?;
                let (shape, data) = values
                    .flatten(N)
                    .map_err(|e| at("values", ("…".to_owned(), e)))?;
                let mut dims = [0usize; N];
                for (d, s) in dims.iter_mut().zip(&shape) {
                    *d = *s;
                }
                Grid::try_new(l, u, dims, Arc::<[f64]>::from(data))
                    .map(SimField::Grid)
                    .map_err(|e| {
                        let key = match e {
                            formation_extremum::field::FieldError::GridBounds { .. } => "upper",
                            _ => "values",
                        };
                        at(key, (format!("shape {shape:?}"), e.to_string()))
                    })
            }
            Self::Sum { terms } => {
                if terms.is_empty() {
                    return Err(at(
                        "terms",
                        ("[]".to_owned(), "at least one term".to_owned()),
                    ));
                }
                let built = terms
                    .iter()
                    .enumerate()
                    .map(|(k, t)| t.build::<N>(&format!("{path}.terms[{k}]")))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(SimField::Sum(built.into()))
            }
        }
    }
}

impl<const N: usize> SimField<N> {
    /// The extremum the seekers look for (the maximum for [`Goal::Maximize`]): exact
    /// for a quadratic (its critical point) and a plume (its centre), the best node of
    /// a grid, and for a sum the best point of a compass search started from each
    /// term's extremum. For the observer's metrics only; no law reads it.
    pub fn extremum(&self, goal: Goal) -> (SVector<f64, N>, f64) {
        let sign = goal.sign::<f64>();
        match self {
            Self::Quadratic(q) => (*q.centre(), q.peak()),
            Self::Gaussian(g) => (*g.centre(), g.amplitude()),
            Self::Grid(g) => g.extreme_node(sign > 0.0).unwrap_or((*g.lower(), f64::NAN)),
            Self::Sum(terms) => {
                let starts: Vec<SVector<f64, N>> =
                    terms.iter().map(|t| t.extremum(goal).0).collect();
                let mut best: Option<(SVector<f64, N>, f64)> = None;
                for start in starts {
                    let found = self.compass_search(start, sign);
                    if best.is_none_or(|b| sign * found.1 > sign * b.1) {
                        best = Some(found);
                    }
                }
                best.unwrap_or((SVector::zeros(), f64::NAN))
            }
        }
    }

    /// The best point of a compass search from `start` (steps from 0.5 m halving to
    /// 1e-9 m), maximizing `sign · f`.
    fn compass_search(&self, start: SVector<f64, N>, sign: f64) -> (SVector<f64, N>, f64) {
        let score = |p: &SVector<f64, N>| {
            let v = self.value(p);
            if v.is_finite() {
                sign * v
            } else {
                f64::NEG_INFINITY
            }
        };
        let (mut p, mut best) = (start, score(&start));
        let mut step = 0.5;
        while step > 1e-9 {
            let mut moved = false;
            for axis in 0..N {
                for dir in [1.0, -1.0] {
                    let mut q = p;
                    if let Some(c) = q.get_mut(axis) {
                        *c += dir * step;
                    }
                    let s = score(&q);
                    if s > best {
                        (p, best) = (q, s);
                        moved = true;
                    }
                }
            }
            if !moved {
                step *= 0.5;
            }
        }
        (p, self.value(&p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> FieldSpec {
        #[derive(Deserialize, Serialize, JsonSchema)]
        struct S {
            field: FieldSpec,
        }
        toml::from_str::<S>(text).unwrap().field
    }

    #[test]
    fn the_quadratic_of_section_4_5_reads_as_written() {
        let f = parse(
            "[field]\nkind = \"quadratic\"\nvalue = 1.0\ncentre = [1.0, 1.0]\nhessian = [[-2.0, 0.0], [0.0, -2.4]]\n",
        );
        let built = f.build::<2>("field").unwrap();
        let z = built.value(&SVector::<f64, 2>::new(0.0, 0.0));
        assert!((z - (1.0 - 1.0 - 1.2)).abs() < 1e-15);
        assert_eq!(
            built.extremum(Goal::Maximize).0,
            SVector::<f64, 2>::new(1.0, 1.0)
        );
        assert!(f.build::<3>("field").is_err());
    }

    #[test]
    fn a_grid_nests_one_level_per_axis_first_axis_outermost() {
        let f = parse(
            "[field]\nkind = \"grid\"\nlower = [0.0, 0.0]\nupper = [2.0, 1.0]\nvalues = [[0.0, 2.0], [1.0, 3.0], [2.0, 4.0]]\n",
        );
        let g = f.build::<2>("field").unwrap();
        assert!((g.value(&SVector::<f64, 2>::new(1.5, 0.25)) - 2.0).abs() < 1e-15);
        let (p, v) = g.extremum(Goal::Maximize);
        assert_eq!((p, v), (SVector::<f64, 2>::new(2.0, 1.0), 4.0));
        let ragged = parse(
            "[field]\nkind = \"grid\"\nlower = [0.0, 0.0]\nupper = [2.0, 1.0]\nvalues = [[0.0, 2.0], [1.0]]\n",
        );
        let (key, _, expected) = ragged.build::<2>("field").unwrap_err();
        assert_eq!(key, "field.values");
        assert!(expected.contains("rectangular"), "{expected}");
    }

    #[test]
    fn the_extremum_of_a_sum_of_plumes_is_found_by_search() {
        let f = parse(
            "[field]\nkind = \"sum\"\nterms = [\n { kind = \"gaussian\", amplitude = 1.0, centre = [1.0, 1.0], width = 0.5 },\n { kind = \"gaussian\", amplitude = 0.5, centre = [1.6, 1.0], width = 0.5 },\n]\n",
        );
        let s = f.build::<2>("field").unwrap();
        let (p, v) = s.extremum(Goal::Maximize);
        // ∂f/∂x = 0 between the two centres, closer to the larger plume
        let d = 1e-6;
        let dx = (s.value(&(p + SVector::<f64, 2>::new(d, 0.0)))
            - s.value(&(p - SVector::<f64, 2>::new(d, 0.0))))
            / (2.0 * d);
        assert!(
            dx.abs() < 1e-6 && p.x > 1.0 && p.x < 1.3 && v > 1.0,
            "{p} {v} {dx}"
        );
    }

    #[test]
    fn bad_fields_name_their_key() {
        let f = parse(
            "[field]\nkind = \"gaussian\"\namplitude = 1.0\ncentre = [0.0, 0.0]\ncovariance = [[1.0, 2.0], [2.0, 1.0]]\n",
        );
        let (key, _, expected) = f.build::<2>("field").unwrap_err();
        assert_eq!(key, "field.covariance");
        assert!(expected.contains("positive definite"), "{expected}");
        let f = parse("[field]\nkind = \"sum\"\nterms = []\n");
        assert_eq!(f.build::<2>("field").unwrap_err().0, "field.terms");
        let f = parse(
            "[field]\nkind = \"quadratic\"\ncentre = [0.0, 0.0]\nhessian = [[1.0, 2.0], [0.0, 1.0]]\n",
        );
        assert_eq!(f.build::<2>("field").unwrap_err().0, "field.hessian");
    }
}
