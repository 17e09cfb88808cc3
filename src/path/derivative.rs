//! Derivatives of sampled data on a non-uniform grid (SPEC 3).
//!
//! The default rule takes the quadratic through the three nearest samples: its slope at the
//! sample is the first derivative (numpy.gradient with edge_order=2, same formulas) and its
//! curvature the second. For noisy paths a local least-squares polynomial of degree P over W
//! samples replaces it. Either way the rule is a set of weights over a window of samples.
//!
//! [`Weights`] serves a stream of windows: on a uniform stretch of the grid the least-squares
//! weights are constants (Savitzky–Golay), computed once per window position and divided by
//! the step; elsewhere each window gets its own weights (`least_squares`).

use super::least_squares::{self, Scratch};
pub use super::least_squares::{MAX_ORDER, Singular};
use crate::error::{Error, Field, OptionProblem, Range, Result, Unit, Why};

/// A derivative rule: window W (odd) and polynomial degree P, W > P ≥ 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stencil {
    window: usize,
    order: usize,
    reference: bool,
}

impl Default for Stencil {
    fn default() -> Self {
        Stencil {
            window: 3,
            order: 2,
            reference: false,
        }
    }
}

/// The error of an `order` outside `range`.
fn order_range(order: usize, range: Range, why: Why) -> Error {
    Error::option(
        Field::Order,
        OptionProblem::OutOfRange {
            value: order as f64,
            range,
            unit: Unit::None,
            why,
        },
    )
}

impl Stencil {
    /// A validated rule.
    pub fn new(window: usize, order: usize) -> Result<Self> {
        if window.is_multiple_of(2) {
            return Err(Error::option(
                Field::Window,
                OptionProblem::Even { value: window },
            ));
        }
        if order < 2 {
            return Err(order_range(
                order,
                Range::AtLeast(2.0),
                Why::SecondDerivative,
            ));
        }
        if order > MAX_ORDER {
            return Err(order_range(
                order,
                Range::AtMost(MAX_ORDER as f64),
                Why::DoublePrecision,
            ));
        }
        if order >= window {
            return Err(Error::option(
                Field::Order,
                OptionProblem::NotBelow {
                    value: order,
                    other: Field::Window,
                    limit: window,
                },
            ));
        }
        Ok(Stencil {
            window,
            order,
            reference: false,
        })
    }

    /// The same rule computed the slow way, for checking the fast one: every least-squares
    /// window by its own QR factorisation, no Savitzky–Golay constants, no recurrence.
    pub fn qr_reference(self) -> Self {
        Stencil {
            reference: true,
            ..self
        }
    }

    /// Samples in the window.
    pub fn window(&self) -> usize {
        self.window
    }

    /// Polynomial degree.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Weights of the first and second derivative at `times[at]`, over all of `times`
    /// (which holds exactly `window` strictly increasing times). Fails, writing nothing
    /// useful, when the least-squares fit is singular or its weights are not finite.
    pub fn weights(
        &self,
        times: &[f64],
        at: usize,
        d1: &mut [f64],
        d2: &mut [f64],
    ) -> Result<(), Singular> {
        if self.window == 3 {
            three_point(times, at, d1, d2);
            return Ok(());
        }
        let mut weights = Weights::new(*self);
        let w = weights.compute(times, at)?;
        for (d, v) in d1.iter_mut().zip(w.d1) {
            *d = v * w.k1;
        }
        for (d, v) in d2.iter_mut().zip(w.d2) {
            *d = v * w.k2;
        }
        Ok(())
    }
}

/// The weights of one window: its first derivative is `k1·Σ d1_j·f_j`, its second
/// `k2·Σ d2_j·f_j`. The scales are 1 except on a uniform window, whose weights are the unit
/// step's (k1 = 1/h, k2 = 1/h²).
#[derive(Debug, Clone, Copy)]
pub struct Scaled<'a> {
    /// First-derivative weights, before `k1`.
    pub d1: &'a [f64],
    /// Second-derivative weights, before `k2`.
    pub d2: &'a [f64],
    /// Scale of the first derivative.
    pub k1: f64,
    /// Scale of the second derivative.
    pub k2: f64,
}

/// A stencil's weights for one window after another, with what can be kept between them.
#[derive(Debug, Clone)]
pub struct Weights {
    stencil: Stencil,
    /// Per window position, the weights of a grid of unit step (filled when first needed;
    /// an error where even an even grid is too wide for the degree).
    unit: Vec<Option<UnitWeights>>,
    scratch: Scratch,
    d1: Vec<f64>,
    d2: Vec<f64>,
}

/// First and second derivative weights of a grid of unit step, or why there are none.
type UnitWeights = Result<(Vec<f64>, Vec<f64>), Singular>;

/// Steps that differ from the window's mean step by at most this share of it make a uniform
/// window: its Savitzky–Golay weights then differ from the window's own least-squares weights
/// by about this share too.
pub const UNIFORM: f64 = 1e-9;

/// The window's mean step when every step is within [`UNIFORM`] of it.
pub fn uniform_step(t: &[f64]) -> Option<f64> {
    let h = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let tolerance = UNIFORM * h;
    t.windows(2)
        .all(|p| (p[1] - p[0] - h).abs() <= tolerance)
        .then_some(h)
}

impl Weights {
    /// Nothing computed yet.
    pub fn new(stencil: Stencil) -> Self {
        Weights {
            stencil,
            unit: Vec::new(),
            scratch: Scratch::default(),
            d1: Vec::new(),
            d2: Vec::new(),
        }
    }

    /// Weights of the first and second derivative at `times[at]`, over all of `times`
    /// (which holds exactly `window` strictly increasing times). Fails when the
    /// least-squares fit is singular or its weights are not finite.
    pub fn compute(&mut self, times: &[f64], at: usize) -> Result<Scaled<'_>, Singular> {
        let Stencil {
            window,
            order,
            reference,
        } = self.stencil;
        debug_assert_eq!(times.len(), window);
        if window > 3
            && !reference
            && let Some(h) = uniform_step(times)
            && self.has_unit(at)
            && let Some(Ok((u1, u2))) = &self.unit[at]
        {
            return Ok(Scaled {
                d1: u1,
                d2: u2,
                k1: 1.0 / h,
                k2: 1.0 / (h * h),
            });
        }
        self.d1.resize(window, 0.0);
        self.d2.resize(window, 0.0);
        let (d1, d2) = (&mut self.d1[..], &mut self.d2[..]);
        if window == 3 {
            three_point(times, at, d1, d2);
        } else if reference {
            least_squares::qr(times, at, order, d1, d2)?;
        } else {
            least_squares::fit(times, at, order, d1, d2, &mut self.scratch)?;
        }
        Ok(Scaled {
            d1,
            d2,
            k1: 1.0,
            k2: 1.0,
        })
    }

    /// Whether there are Savitzky–Golay weights at window position `at` (unit step), by the
    /// same fit as a non-uniform window's, computing them the first time; not where that fit
    /// is singular (each window then decides for itself).
    fn has_unit(&mut self, at: usize) -> bool {
        let Stencil { window, order, .. } = self.stencil;
        if self.unit.is_empty() {
            self.unit.resize(window, None);
        }
        let scratch = &mut self.scratch;
        let slot = self.unit[at].get_or_insert_with(|| {
            let grid: Vec<f64> = (0..window).map(|j| j as f64).collect();
            let (mut u1, mut u2) = (vec![0.0; window], vec![0.0; window]);
            least_squares::fit(&grid, at, order, &mut u1, &mut u2, scratch).map(|()| (u1, u2))
        });
        slot.is_ok()
    }
}

/// The quadratic through three samples, differentiated at sample `at` (0, 1 or 2), with
/// numpy.gradient's formulas for the first derivative.
fn three_point(t: &[f64], at: usize, d1: &mut [f64], d2: &mut [f64]) {
    let h1 = t[1] - t[0];
    let h2 = t[2] - t[1];
    let w = match at {
        0 => [
            -(2.0 * h1 + h2) / (h1 * (h1 + h2)),
            (h1 + h2) / (h1 * h2),
            -h1 / (h2 * (h1 + h2)),
        ],
        1 => [
            -h2 / (h1 * (h2 + h1)),
            (h2 - h1) / (h2 * h1),
            h1 / (h2 * (h2 + h1)),
        ],
        _ => [
            h2 / (h1 * (h1 + h2)),
            -(h2 + h1) / (h1 * h2),
            (2.0 * h2 + h1) / (h2 * (h1 + h2)),
        ],
    };
    d1.copy_from_slice(&w);
    d2.copy_from_slice(&[
        2.0 / (h1 * (h1 + h2)),
        -2.0 / (h1 * h2),
        2.0 / (h2 * (h1 + h2)),
    ]);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(w: &[f64], f: &[f64]) -> f64 {
        w.iter().zip(f).map(|(a, b)| a * b).sum()
    }

    /// The weights of a stream's window, scaled.
    fn scaled(weights: &mut Weights, t: &[f64], at: usize) -> (Vec<f64>, Vec<f64>) {
        let w = weights.compute(t, at).unwrap();
        (
            w.d1.iter().map(|v| v * w.k1).collect(),
            w.d2.iter().map(|v| v * w.k2).collect(),
        )
    }

    #[test]
    fn three_point_matches_least_squares_of_degree_two() {
        let t = [0.1, 0.35, 0.42];
        for at in 0..3 {
            let (mut a1, mut a2, mut b1, mut b2) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
            three_point(&t, at, &mut a1, &mut a2);
            least_squares::qr(&t, at, 2, &mut b1, &mut b2).unwrap();
            for j in 0..3 {
                assert!((a1[j] - b1[j]).abs() < 1e-9 * a1[j].abs().max(1.0));
                assert!((a2[j] - b2[j]).abs() < 1e-9 * a2[j].abs().max(1.0));
            }
        }
    }

    #[test]
    fn least_squares_is_exact_on_its_degree() {
        let t: Vec<f64> = (0..7)
            .map(|k| k as f64 * 0.1 + 0.01 * (k * k) as f64)
            .collect();
        let f: Vec<f64> = t
            .iter()
            .map(|&x| 1.0 - 2.0 * x + 3.0 * x * x - 0.5 * x * x * x)
            .collect();
        let stencil = Stencil::new(7, 3).unwrap();
        let (mut d1, mut d2) = ([0.0; 7], [0.0; 7]);
        for at in 0..7 {
            stencil.weights(&t, at, &mut d1, &mut d2).unwrap();
            let x = t[at];
            assert!((apply(&d1, &f) - (-2.0 + 6.0 * x - 1.5 * x * x)).abs() < 1e-9);
            assert!((apply(&d2, &f) - (6.0 - 3.0 * x)).abs() < 1e-9);
        }
    }

    #[test]
    fn a_singular_fit_is_an_error_not_zero_weights() {
        let t = least_squares::BUNCHED;
        let (mut d1, mut d2) = ([0.0; 5], [0.0; 5]);
        let stencil = Stencil::new(5, 3).unwrap();
        assert_eq!(stencil.weights(&t, 2, &mut d1, &mut d2), Err(Singular));
    }

    #[test]
    fn uniform_windows_get_the_savitzky_golay_weights() {
        // The classic tables, W = 5, P = 2: (−2, −1, 0, 1, 2)/10 and (2, −1, −2, −1, 2)/7.
        let h = 0.1;
        let t: Vec<f64> = (0..5).map(|k| 3.0 + h * k as f64).collect();
        let mut weights = Weights::new(Stencil::new(5, 2).unwrap());
        let (d1, d2) = scaled(&mut weights, &t, 2);
        let s1 = [-0.2, -0.1, 0.0, 0.1, 0.2].map(|v| v / h);
        let s2 = [2.0, -1.0, -2.0, -1.0, 2.0].map(|v| v / (7.0 * h * h));
        for j in 0..5 {
            assert!((d1[j] - s1[j]).abs() < 1e-12 * 2.0 / h, "{d1:?}");
            assert!((d2[j] - s2[j]).abs() < 1e-12 * 2.0 / (h * h), "{d2:?}");
        }
    }

    #[test]
    fn a_window_is_uniform_when_its_steps_agree_to_1e_9() {
        let t = |late: f64| {
            [
                0.0,
                1.0,
                2.0,
                3.0 + late,
                4.0 + late,
                5.0 + late,
                6.0 + late,
            ]
        };
        assert_eq!(uniform_step(&t(0.0)), Some(1.0));
        assert!(uniform_step(&t(0.8e-9)).is_some());
        assert_eq!(uniform_step(&t(1.2e-9)), None);
        assert_eq!(uniform_step(&t(-1.2e-9)), None);
    }

    #[test]
    fn weights_of_a_nearly_uniform_window_are_within_its_spread_of_its_own() {
        // Steps of 0.01 from t = 1000, each off by up to 5e-10 of a step: the constants
        // differ from the QR of these very times by about that share.
        let t: Vec<f64> = (0..9)
            .map(|k| 1000.0 + 0.01 * k as f64 + 5e-12 * ((k * k) % 3) as f64)
            .collect();
        assert!(uniform_step(&t).is_some());
        let mut weights = Weights::new(Stencil::new(9, 4).unwrap());
        for at in 0..9 {
            let (a1, a2) = scaled(&mut weights, &t, at);
            let (mut b1, mut b2) = ([0.0; 9], [0.0; 9]);
            least_squares::qr(&t, at, 4, &mut b1, &mut b2).unwrap();
            let m1 = b1.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let m2 = b2.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for j in 0..9 {
                assert!((a1[j] - b1[j]).abs() < 1e-8 * m1, "{a1:?} vs {b1:?}");
                assert!((a2[j] - b2[j]).abs() < 1e-8 * m2, "{a2:?} vs {b2:?}");
            }
        }
    }

    #[test]
    fn bad_stencils_are_refused() {
        assert!(Stencil::new(4, 2).is_err());
        assert!(Stencil::new(5, 5).is_err());
        assert!(Stencil::new(5, 1).is_err());
        assert!(Stencil::new(31, 4).is_ok());
    }
}
