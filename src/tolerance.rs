//! The tolerances that must agree across modules, in one place with the reasons for their
//! values and the orderings between them (asserted in the tests below).
//!
//! `retime` writes timings that `check` must pass: its aim ([`AIM_BELOW`]), its repairs
//! (above [`CHECK_NOISE`]) and its iterations ([`SOLVED`], [`ROUNDING_GUARD`]) are only right
//! relative to what `check` rejects ([`LIMIT`]) and how far `check`'s own rounding moves a
//! ratio ([`CHECK_NOISE`]). A tolerance with a single local job (a search's first step, a
//! floor against a zero division) stays a named constant beside its one use.
//!
//! What does not have to agree, and why: `check`'s slowdown shortcut for the motor's current
//! and voltage (`drive::limits`) keeps [`ROUNDING_GUARD`] of headroom so that it is a shortcut
//! of the exact answer; it judges no retimed row (the rows are judged by the ratios at k = 1,
//! against [`LIMIT`]), so retime's aim does not lean on it.

/// `check`'s threshold: a ratio to a limit above this breaks the limit (SPEC 10). `check`
/// keeps no headroom of its own: whatever room rounding needs is the writer's to leave
/// ([`AIM_BELOW`]).
pub(crate) const LIMIT: f64 = 1.0;

/// How far (relative) the rounding of `check`'s numeric derivatives alone moves a ratio to
/// a limit: its second differences round by about ε·|x|/Δt², a part in 10⁶ of the
/// acceleration where samples are 10 µs apart. A written row this close above retime's aim
/// is noise, not a broken limit, and is not repaired. Must be below [`AIM_BELOW`], so that a
/// profile that just meets its aim still passes `check` at `--margin 0`.
pub(crate) const CHECK_NOISE: f64 = 1e-6;

/// retime's passes aim this much (relative) below 1 − margin: enough that [`CHECK_NOISE`]
/// and the passes' own residuals ([`SOLVED`], [`ROUNDING_GUARD`]) stay below `check`'s
/// [`LIMIT`] at `--margin 0`, and that the repairs are not sent after rounding noise; small
/// enough to cost nothing visible (4 µs in a second of motion).
pub(crate) const AIM_BELOW: f64 = 4e-6;

/// The relative accuracy of retime's iterations: the backward pass's bracketed search for a
/// point's largest ṡ², and the fixed-point steps of the accelerations arriving at the next
/// point. A residual of this size shows in a limit's ratio at most about as much, far inside
/// [`AIM_BELOW`] beside [`CHECK_NOISE`].
pub(crate) const SOLVED: f64 = 1e-10;

/// A relative step that puts a computed boundary on the safe side of its own rounding (a few
/// ε over a handful of operations): a root of the passes taken this much lower, a load kept
/// this much below the static one, the u from which a wheel surely rolls this much above the
/// computed one, `check`'s slowdown shortcut this much inside the limit. Far above
/// `f64::EPSILON` times the operations' count and above what a settled secant step still
/// misses ([`SECANT_SETTLED`]²); far below [`AIM_BELOW`], so that it costs no visible speed.
pub(crate) const ROUNDING_GUARD: f64 = 1e-9;

/// A secant step this small (relative) has settled (retime's backward pass): its root is
/// then taken [`ROUNDING_GUARD`] lower, which covers the error left after a settled step of a
/// superlinear method (about the step's square, times the curvature's scale).
pub(crate) const SECANT_SETTLED: f64 = 1e-7;

/// A force below this share of the fair load M·g/N is rounding, i.e. zero (`check`'s loads and
/// traction): a centre of mass exactly on the line between two wheels leaves the third with
/// 1e-13 N of load and of traction, whose ratio is noise. Above the rounding of a sum of terms
/// of the fair load's size (a few ε), far below [`CHECK_NOISE`].
pub(crate) const NEGLIGIBLE_FORCE: f64 = 1e-9;

/// retime's judge of a wheel whose static load alone (at rest) is above the lift limit's aim
/// accepts this share of the fair load above that static part, for `check`'s derivatives:
/// above [`CHECK_NOISE`] (the load's inertial part, like any ratio, moves by that), and below
/// the default margin (0.005) so that the margin still means something there.
pub(crate) const STATIC_LIFT_ROOM: f64 = 1e-4;

/// The orderings between the tolerances above, each (what it guarantees, the smaller, the
/// larger), as the tests check them.
#[cfg(test)]
const ORDERINGS: &[(&str, f64, f64)] = &[
    (
        "retime's aim at --margin 0, moved by twice check's noise, the iterations' residual and \
         a guard, stays inside check's threshold",
        LIMIT * (1.0 - AIM_BELOW) * (1.0 + 2.0 * (CHECK_NOISE + SOLVED + ROUNDING_GUARD)),
        LIMIT,
    ),
    (
        "the aim leaves room for check's noise twice",
        2.0 * CHECK_NOISE,
        AIM_BELOW,
    ),
    (
        "the iterations' residual shows nowhere",
        100.0 * SOLVED,
        CHECK_NOISE,
    ),
    (
        "a rounding guard costs no visible speed",
        100.0 * ROUNDING_GUARD,
        CHECK_NOISE,
    ),
    (
        "a negligible force is far below check's noise",
        100.0 * NEGLIGIBLE_FORCE,
        CHECK_NOISE,
    ),
    (
        "a rounding guard is far above rounding",
        1e4 * f64::EPSILON,
        ROUNDING_GUARD,
    ),
    (
        "a negligible force is far above rounding",
        1e4 * f64::EPSILON,
        NEGLIGIBLE_FORCE,
    ),
    (
        "the iterations' accuracy is above rounding",
        1e4 * f64::EPSILON,
        SOLVED,
    ),
    (
        "the guard covers what a settled secant step misses",
        100.0 * SECANT_SETTLED * SECANT_SETTLED,
        ROUNDING_GUARD,
    ),
    (
        "a settled secant step is inside the aim",
        SECANT_SETTLED,
        AIM_BELOW,
    ),
    (
        "the static load's room covers check's noise",
        10.0 * CHECK_NOISE,
        STATIC_LIFT_ROOM,
    ),
    (
        "the static load's room is inside the default margin",
        STATIC_LIFT_ROOM,
        0.005,
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The orderings the module doc promises: retime's aim below `check`'s threshold by more
    /// than `check`'s rounding noise and the passes' residuals, the guards above rounding and
    /// far below the aim.
    #[test]
    fn retimes_aim_stays_below_checks_threshold_by_more_than_its_noise() {
        for &(what, smaller, larger) in ORDERINGS {
            assert!(
                smaller < larger,
                "{what}: {smaller:e} is not below {larger:e}"
            );
        }
    }
}
