//! A robot's wheels as Choreo's four swerve modules: which wheel is FL, FR, BL, BR, and each
//! one's push on the robot in the field frame (Choreo's module forces `fx`, `fy`).

use std::fmt;

use crate::drive::Dynamics;
use crate::model::Robot;
use crate::path::State;

/// Why a written trajectory's module forces are zeros.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum NoForces {
    /// The robot does not have 4 wheels.
    WheelCount(usize),
    /// The robot's 4 wheels are not one in each quadrant of the body frame.
    Positions,
    /// The robot has no mass, so no forces.
    NoMass,
}

impl fmt::Display for NoForces {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NoForces::WheelCount(n) => write!(
                f,
                "the robot has {n} wheels, not Choreo's 4 modules: module forces fx, fy are \
                 written as zeros"
            ),
            NoForces::Positions => f.write_str(
                "the robot's 4 wheels are not one front-left, front-right, back-left and \
                 back-right (x > 0 front, y > 0 left): module forces fx, fy are written as zeros",
            ),
            NoForces::NoMass => {
                f.write_str("the robot has no mass: module forces fx, fy are written as zeros")
            }
        }
    }
}

/// The robot's wheel for each of Choreo's modules, in its order FL, FR, BL, BR.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModuleMap {
    wheels: Result<[usize; 4], NoForces>,
}

impl ModuleMap {
    /// The map of `robot`'s wheels by their contact points' quadrant (x > 0 front, y > 0 left
    /// in the body frame), one wheel to each module; none for another wheel count, a wheel on
    /// an axis or two in one quadrant.
    pub fn of(robot: &Robot) -> ModuleMap {
        ModuleMap {
            wheels: quadrants(robot).and_then(|w| {
                if robot.body().is_some() {
                    Ok(w)
                } else {
                    Err(NoForces::NoMass)
                }
            }),
        }
    }

    /// The robot's wheel index for FL, FR, BL, BR, when the wheels map one to one.
    pub fn wheels(&self) -> Option<[usize; 4]> {
        self.wheels.ok()
    }

    /// Why the module forces are zeros, for the caller to print; `None` when they are not.
    pub fn note(&self) -> Option<NoForces> {
        self.wheels.err()
    }

    /// The module forces (fx, fy) at state `s`, N, field frame, order FL, FR, BL, BR: each
    /// mapped wheel's push ([`Dynamics::pushes`]); zeros when the wheels do not map (see
    /// [`ModuleMap::note`]). `dynamics` is the robot's this map was made from.
    pub fn forces(&self, dynamics: &Dynamics, s: &State) -> ([f64; 4], [f64; 4]) {
        let Ok(wheels) = self.wheels else {
            return ([0.0; 4], [0.0; 4]);
        };
        let mut push = [[0.0; 2]; 4];
        dynamics.pushes(s, &mut push);
        (wheels.map(|i| push[i][0]), wheels.map(|i| push[i][1]))
    }
}

/// The wheel in each quadrant, FL, FR, BL, BR.
pub(super) fn quadrants(robot: &Robot) -> Result<[usize; 4], NoForces> {
    let wheels = robot.wheels();
    if wheels.len() != 4 {
        return Err(NoForces::WheelCount(wheels.len()));
    }
    let mut found = [None; 4];
    for (i, w) in wheels.iter().enumerate() {
        let [x, y] = w.position;
        let slot = match (x > 0.0, x < 0.0, y > 0.0, y < 0.0) {
            (true, _, true, _) => 0,
            (true, _, _, true) => 1,
            (_, true, true, _) => 2,
            (_, true, _, true) => 3,
            _ => return Err(NoForces::Positions),
        };
        if found[slot].replace(i).is_some() {
            return Err(NoForces::Positions);
        }
    }
    // Four wheels, none on an axis and no quadrant twice: every slot is filled.
    Ok(found.map(|i| i.unwrap_or_default()))
}
