//! A validated robot: wheels in the one general model, optional body parameters, and the
//! matrices that depend on the geometry alone (J₀, its pseudo-inverse, the force map
//! diag(r)·A₀⁺), built once when the robot is loaded.

use nalgebra::DMatrix;

use super::dialect::ModelKind;
use super::spec;
use super::wheel::{Convention, Wheel};
use crate::error::{Error, Result};

/// Standard gravity, m/s², used when the robot file gives none.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Mass properties of the cart; present only when the robot file gives a mass.
///
/// The fields are private: the load map is derived from the wheels' contact points and the
/// centre of mass, and the defaults are recorded beside the values they produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub(super) mass: f64,
    pub(super) inertia: f64,
    pub(super) inertia_is_default: bool,
    pub(super) rolling_resistance: f64,
    pub(super) gravity: f64,
    pub(super) center_of_mass: [f64; 2],
    pub(super) com_height: f64,
    pub(super) load_model: bool,
    pub(super) wheel_friction: Option<f64>,
    pub(super) load_map: Vec<[f64; 3]>,
}

impl Body {
    /// Mass M, kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Moment of inertia J_r about the centre, kg·m².
    pub fn inertia(&self) -> f64 {
        self.inertia
    }

    /// True when [`Body::inertia`] is the default ½·M·max R_i² (equation 2.3).
    pub fn inertia_is_default(&self) -> bool {
        self.inertia_is_default
    }

    /// Rolling resistance η, m.
    pub fn rolling_resistance(&self) -> f64 {
        self.rolling_resistance
    }

    /// Gravity g, m/s².
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Centre of mass (c_x, c_y) in the body frame, m from the path's reference point.
    pub fn center_of_mass(&self) -> [f64; 2] {
        self.center_of_mass
    }

    /// Height h of the centre of mass, m.
    pub fn com_height(&self) -> f64 {
        self.com_height
    }

    /// True when the centre of mass or its height is given: the normal loads follow the
    /// weight's position and the inertial moments (SPEC 9) instead of M·g/N each.
    pub fn load_model(&self) -> bool {
        self.load_model
    }

    /// Friction coefficient μ of the wheels on the floor, if given.
    pub fn wheel_friction(&self) -> Option<f64> {
        self.wheel_friction
    }

    /// Rows of P⁺ (N×3): N_i = row_i · (M·g, −h·M·a_x, −h·M·a_y), a the body-frame
    /// acceleration of the centre of mass (SPEC 9, minimum norm for N > 3).
    pub fn load_map(&self) -> &[[f64; 3]] {
        &self.load_map
    }
}

/// The geometry-only matrices of one convention, row by row.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Matrices {
    /// Rows of J₀ (N×3): ω_i = row_i · (u, v, φ̇), body-frame twist.
    pub j0: Vec<[f64; 3]>,
    /// Rows of J₀⁺ (3×N): the least-squares body twist of a set of wheel speeds.
    pub j0_pinv: [Vec<f64>; 3],
    /// Rows of diag(r)·A₀⁺ (N×3), A₀ = J₀ᵀ·diag(r): the inertial torque of wheel i is
    /// row_i · F_body (equation 2.10 with the rotation taken out).
    pub torque: Vec<[f64; 3]>,
}

impl Matrices {
    /// Builds the matrices of `wheels` under `convention`; fails only if neither QR nor SVD
    /// gives a pseudo-inverse, which for a validated robot means values too extreme to compute
    /// with.
    pub(crate) fn new(wheels: &[Wheel], convention: Convention) -> Result<Self> {
        let n = wheels.len();
        let j0: Vec<[f64; 3]> = wheels.iter().map(|w| w.row(convention)).collect();
        let jm = DMatrix::from_fn(n, 3, |i, j| j0[i][j]);
        let jp = pseudo_inverse(&jm)?;
        let row = |i: usize| jp.row(i).iter().copied().collect::<Vec<f64>>();
        // A₀ = J₀ᵀ·diag(r), 3×N.
        let a0 = DMatrix::from_fn(3, n, |i, j| j0[j][i] * wheels[j].radius);
        let ap = pseudo_inverse(&a0)?;
        let torque = (0..n)
            .map(|i| {
                let r = wheels[i].radius;
                [r * ap[(i, 0)], r * ap[(i, 1)], r * ap[(i, 2)]]
            })
            .collect();
        Ok(Matrices {
            j0,
            j0_pinv: [row(0), row(1), row(2)],
            torque,
        })
    }
}

/// The Moore–Penrose pseudo-inverse of a matrix of full rank (J₀, N×3, full column rank; A₀
/// and the load matrix P, 3×N, full row rank), by Householder QR of the tall one of the matrix
/// and its transpose: M = Q·R gives M⁺ = R⁻¹·Qᵀ, and a wide M has M⁺ = ((Mᵀ)⁺)ᵀ = Q·R⁻ᵀ.
/// Backward stable, so J₀⁺·J₀ and A₀·A₀⁺ are I to a few ε on a well-conditioned robot
/// (nalgebra's SVD left 1.6e-10 on a 4-wheel mecanum base of condition number 2, issue 20).
/// Where the QR's unscaled column norms underflow or overflow (rows of J₀ 1e300 apart: a
/// wheel of radius 1e-300 beside ordinary ones), the SVD as before; an error when that fails
/// too, which for a validated robot means values too extreme to compute with.
pub(crate) fn pseudo_inverse(m: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    if m.nrows() < m.ncols() {
        return Ok(pseudo_inverse(&m.transpose())?.transpose());
    }
    if let Some(p) = qr_pseudo_inverse(m) {
        return Ok(p);
    }
    let fail = || Error::Unusable {
        reason: crate::error::UnusableReason::NoDecomposition,
    };
    let svd = m
        .clone()
        .try_svd_unordered(true, true, 5.0 * f64::EPSILON, 0)
        .ok_or_else(fail)?;
    let p = svd.pseudo_inverse(0.0).map_err(|_| fail())?;
    if p.iter().all(|v| v.is_finite()) {
        Ok(p)
    } else {
        Err(fail())
    }
}

/// R⁻¹·Qᵀ of a tall M = Q·R, each column first scaled by a power of two near its largest
/// entry (M = M′·C, so M⁺ = C⁻¹·M′⁺: exact, the same digits); `None` when R has a zero or
/// non-finite diagonal or the result is not finite.
fn qr_pseudo_inverse(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let scale: Vec<f64> = m
        .column_iter()
        .map(|c| power_of_two_below(c.amax()))
        .collect();
    let mut scaled = m.clone();
    for (mut c, s) in scaled.column_iter_mut().zip(&scale) {
        c /= *s;
    }
    let qr = scaled.qr();
    let r = qr.r();
    if !r.diagonal().iter().all(|d| d.is_finite() && *d != 0.0) {
        return None;
    }
    let mut p = r.solve_upper_triangular(&qr.q().transpose())?;
    for (mut row, s) in p.row_iter_mut().zip(&scale) {
        row /= *s;
    }
    p.iter().all(|v| v.is_finite()).then_some(p)
}

/// The largest power of two not above `m` (1 for 0, subnormal or non-finite m).
fn power_of_two_below(m: f64) -> f64 {
    if m.is_finite() && m >= f64::MIN_POSITIVE {
        f64::from_bits(m.to_bits() & (0x7ff << 52))
    } else {
        1.0
    }
}

/// A robot that has passed every check and can follow any path.
///
/// Built only by validation ([`Robot::from_yaml`], [`Robot::builder`], `TryFrom<RobotSpec>`);
/// the fields are private because the matrices are computed once from the wheels, and a
/// wheel changed afterwards would leave them stale.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Name from the file, if any.
    pub(super) name: Option<String>,
    /// The dialect the file was written in.
    pub(super) model: ModelKind,
    /// The wheels, N ≥ 3.
    pub(super) wheels: Vec<Wheel>,
    /// Mass properties; `None` means kinematics only.
    pub(super) body: Option<Body>,
    /// V_b, the voltage available to every motor, if the file gives it.
    pub(super) battery: Option<f64>,
    /// The battery with its resistance and brownout, when the file gives `battery` as a map.
    pub(super) battery_map: Option<super::Battery>,
    /// J₀ and friends with the corrected equations.
    pub(super) corrected: Matrices,
    /// The same with equation 4.7 as printed.
    pub(super) as_printed: Matrices,
    /// What looks like a mistake in the file but is not an error.
    pub(super) warnings: Vec<String>,
}

/// Singular-value summary of J₀.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Conditioning {
    /// Numerical rank (singular values above a relative 1e-10).
    pub rank: usize,
    /// Largest over smallest singular value.
    pub condition_number: f64,
    /// Singular values, largest first.
    pub singular_values: [f64; 3],
}

impl Robot {
    /// Parses and validates a robot description in YAML.
    pub fn from_yaml(text: &str) -> Result<Robot> {
        Robot::try_from(spec::parse(text)?)
    }

    /// Name from the file, if any.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The dialect the robot was described in.
    pub fn model(&self) -> ModelKind {
        self.model
    }

    /// The wheels, N ≥ 3, in the file's order.
    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// Mass properties; `None` means kinematics only.
    pub fn body(&self) -> Option<&Body> {
        self.body.as_ref()
    }

    /// V_b, the voltage available to every motor, if the file gives it (else each motor's
    /// nominal voltage, see [`Robot::battery_for`]).
    pub fn battery(&self) -> Option<f64> {
        self.battery
    }

    /// The battery with its resistance and brownout (SPEC 12), when the file gives `battery`
    /// as a map; `None` for a number or none (the bus then stays at V_b).
    pub fn battery_model(&self) -> Option<&super::Battery> {
        self.battery_map.as_ref()
    }

    /// This robot with `volts` as V_b where its file gives no `battery` and a wheel has a
    /// motor (a PathPlanner path's `nominalVoltage`); as it is otherwise, and for `volts`
    /// that is not a number > 0.
    pub fn with_default_battery(mut self, volts: f64) -> Robot {
        let has_motor = self.wheels.iter().any(|w| w.motor.is_some());
        if self.battery.is_none() && has_motor && volts.is_finite() && volts > 0.0 {
            self.battery = Some(volts);
        }
        self
    }

    /// The geometry-only matrices for `convention`.
    pub fn matrices(&self, convention: Convention) -> &Matrices {
        match convention {
            Convention::Corrected => &self.corrected,
            Convention::AsPrinted => &self.as_printed,
        }
    }

    /// Rank and condition number of J₀ (corrected convention).
    pub fn conditioning(&self) -> Conditioning {
        let j0 = &self.corrected.j0;
        conditioning(&DMatrix::from_fn(j0.len(), 3, |i, j| j0[i][j]))
    }

    /// max_i R_i, the radius of the cylinder of equation 2.3 and the robot's length scale.
    pub fn max_distance(&self) -> f64 {
        max_distance(&self.wheels)
    }

    /// What looks like a mistake in the file but is not an error (degrees in a radian file,
    /// rollers that are probably mirrored); the binary prints these unless `--quiet`.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// V_b for wheel `i`: the file's `battery`, else its motor's nominal voltage; `None` for
    /// a wheel without a motor, or no wheel `i`.
    pub fn battery_for(&self, i: usize) -> Option<f64> {
        let motor = self.wheels.get(i)?.motor.as_ref()?;
        Some(self.battery.unwrap_or(motor.datasheet().nominal_voltage))
    }
}

/// max_i R_i of a set of wheels.
pub(crate) fn max_distance(wheels: &[Wheel]) -> f64 {
    wheels.iter().map(Wheel::distance).fold(0.0, f64::max)
}

/// Rank, condition number and singular values of a 3-column matrix.
pub(crate) fn conditioning(m: &DMatrix<f64>) -> Conditioning {
    let mut sv: Vec<f64> = m.singular_values().iter().copied().collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    sv.resize(3, 0.0);
    let rank = sv.iter().filter(|&&s| s > sv[0] * 1e-10).count();
    Conditioning {
        rank,
        condition_number: if sv[2] > 0.0 {
            sv[0] / sv[2]
        } else {
            f64::INFINITY
        },
        singular_values: [sv[0], sv[1], sv[2]],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KIWI: &str = "
model: omni
angle_unit: deg
mass: 10
wheels:
  - {radius: 0.05, distance: 0.2, alpha: 90, theta: 0}
  - {radius: 0.05, distance: 0.2, alpha: 210, theta: 120}
  - {radius: 0.05, distance: 0.2, alpha: 330, theta: 240}
";

    #[test]
    fn kiwi_loads_with_default_inertia_and_names() {
        let robot = Robot::from_yaml(KIWI).unwrap();
        let body = robot.body.clone().unwrap();
        assert_eq!(body.inertia, 0.5 * 10.0 * 0.2 * 0.2);
        assert!(body.inertia_is_default);
        let names: Vec<_> = robot.wheels.iter().map(|w| w.name.as_str()).collect();
        assert_eq!(names, ["1", "2", "3"]);
        assert_eq!(robot.conditioning().rank, 3);
    }

    /// A default battery fills only a robot with motors whose file gives none.
    #[test]
    fn a_default_battery_never_overrides_the_file() {
        let frc = Robot::from_yaml(include_str!("../../robots/mecanum_frc.yaml")).unwrap();
        assert_eq!(frc.battery(), Some(12.0));
        assert_eq!(frc.clone().with_default_battery(10.0).battery(), Some(12.0));
        let mut without = frc.clone();
        without.battery = None;
        assert_eq!(without.battery_for(0), Some(12.0));
        let nominal = without.clone().with_default_battery(11.5);
        assert_eq!(
            (nominal.battery(), nominal.battery_for(3)),
            (Some(11.5), Some(11.5))
        );
        assert_eq!(without.clone().with_default_battery(-1.0).battery(), None);
        let kiwi = Robot::from_yaml(KIWI).unwrap().with_default_battery(12.0);
        assert_eq!(kiwi.battery(), None);
    }

    #[test]
    fn other_dialect_key_names_wheel_and_key() {
        let text = KIWI.replace("theta: 120}", "theta: 120, delta: 45}");
        let err = Robot::from_yaml(&text).unwrap_err().to_string();
        assert!(
            err.starts_with("wheels[1] ('2').delta: not a key of model omni"),
            "{err}"
        );
    }

    #[test]
    fn radial_omni_wheels_are_rank_deficient() {
        // Rolling directions along R_i: every line of action passes through the centre.
        let text = KIWI
            .replace("alpha: 90", "alpha: 0")
            .replace("alpha: 210", "alpha: 120")
            .replace("alpha: 330", "alpha: 240");
        let err = Robot::from_yaml(&text).unwrap_err().to_string();
        assert!(err.contains("rank 2 < 3"), "{err}");
    }
}
