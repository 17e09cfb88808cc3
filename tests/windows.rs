//! Least-squares windows (`--window W --order P`): the fast weights (Savitzky–Golay constants
//! on uniform windows, the orthogonal-polynomial recurrence elsewhere) against the per-window
//! QR they replace, on every shipped trajectory; and a singular window is still an error.

mod common;

use common::{TRAJECTORIES, kiwi};
use omnidrive::error::Error;
use omnidrive::path::HeadingUnit;
use omnidrive::{Converter, Options, PathOptions, Stencil};

/// The window options worth comparing: the README's, the benchmark's, a high degree.
const STENCILS: [(usize, usize); 5] = [(5, 2), (7, 2), (7, 3), (11, 6), (31, 3)];

/// `convert --emit state` of a shipped trajectory: the rows t, x, y, phi, dx, …, ddphi, ….
fn states(trajectory: &str, stencil: Stencil) -> Vec<Vec<f64>> {
    let text =
        std::fs::read_to_string(common::root().join(format!("trajectories/{trajectory}.csv")))
            .unwrap();
    let heading_unit = if trajectory.ends_with("_deg") {
        HeadingUnit::Degrees
    } else {
        HeadingUnit::Radians
    };
    let path = PathOptions {
        stencil,
        heading_unit,
        ..PathOptions::default()
    };
    common::states(&text, path)
}

/// Every derivative the fast weights give equals the QR's to 1e-12 of the size of its terms
/// (Σ|w_j·f_j| with the QR's weights: what rounding the samples alone moves it by, ×10⁴).
/// Pose files differentiate the pose (columns 1–3) into velocity and acceleration; twist files
/// the integrated world velocity (columns 4–6) into acceleration.
#[test]
fn fast_windows_equal_the_qr_on_every_shipped_trajectory() {
    let mut worst = (0.0f64, String::new());
    for trajectory in TRAJECTORIES {
        let pose = !trajectory.contains("twist");
        for (w, p) in STENCILS {
            let stencil = Stencil::new(w, p).unwrap();
            let fast = states(trajectory, stencil);
            let slow = states(trajectory, stencil.qr_reference());
            assert_eq!(fast.len(), slow.len());
            let n = slow.len();
            let times: Vec<f64> = slow.iter().map(|r| r[0]).collect();
            let (mut d1, mut d2) = (vec![0.0; w], vec![0.0; w]);
            for k in 0..n {
                let lo = k.saturating_sub(w / 2).min(n - w);
                stencil
                    .qr_reference()
                    .weights(&times[lo..lo + w], k - lo, &mut d1, &mut d2)
                    .unwrap();
                // (weights, sample column, derivative column)
                let mut checks = vec![];
                for c in 0..3 {
                    if pose {
                        checks.push((&d1, 1 + c, 4 + c));
                        checks.push((&d2, 1 + c, 7 + c));
                    } else {
                        checks.push((&d1, 4 + c, 7 + c));
                    }
                }
                for (weights, from, to) in checks {
                    let size: f64 = (0..w)
                        .map(|j| (weights[j] * slow[lo + j][from]).abs())
                        .sum();
                    let gap = (fast[k][to] - slow[k][to]).abs();
                    assert!(
                        gap <= 1e-12 * size,
                        "{trajectory} W {w} P {p} line {}: column {to} {} vs {} (terms {size:e})",
                        k + 2,
                        fast[k][to],
                        slow[k][to],
                    );
                    if size > 0.0 && gap / size > worst.0 {
                        worst = (gap / size, format!("{trajectory} W {w} P {p} column {to}"));
                    }
                }
            }
        }
    }
    eprintln!("worst gap / terms: {:e} ({})", worst.0, worst.1);
}

/// Times a few ulps apart cannot carry a cubic: the conversion fails with the derivative error
/// at the first sample whose window holds them (line 2), as with the per-window QR, and never
/// writes zero weights.
#[test]
fn a_singular_window_is_an_error_naming_its_line() {
    let e = f64::EPSILON;
    let mut text = String::from("t,x,y,phi\n");
    for t in [
        0.0,
        1.0,
        1.0 + e,
        1.0 + 2.0 * e,
        1.0 + 3.0 * e,
        2.0,
        3.0,
        4.0,
    ] {
        text += &format!("{t:?},{t:?},0,0\n");
    }
    for stencil in [
        Stencil::new(5, 3).unwrap(),
        Stencil::new(5, 3).unwrap().qr_reference(),
    ] {
        let options = Options {
            path: PathOptions {
                stencil,
                ..PathOptions::default()
            },
            ..Options::default()
        };
        let mut out = Vec::new();
        let err = Converter::new(&kiwi(), options)
            .unwrap()
            .run(text.as_bytes(), &mut out)
            .unwrap_err();
        assert!(
            matches!(err, Error::Derivative { line: 2, window: 5 }),
            "{err}"
        );
    }
}
