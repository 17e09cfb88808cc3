//! The options a caller passes, named by the field of the library's options struct that holds
//! each one ([`Field`]): what the binary maps to a flag and a binding to a keyword argument.

use std::fmt;

/// An option, as the field of the library's options struct (or the argument of its
/// validating constructor) that holds it.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    /// `window` of [`crate::Stencil::new`]: samples in the derivative window.
    Window,
    /// `order` of [`crate::Stencil::new`]: degree of the fitted polynomial.
    Order,
    /// [`crate::Options::standstill`].
    Standstill,
    /// [`crate::convert::Emit::electrical`].
    EmitElectrical,
    /// [`crate::convert::Emit::loads`].
    EmitLoads,
    /// The field delimiter of an input (`delimiter` of every options struct).
    Delimiter,
    /// The column map of [`crate::io::Columns::with_map`].
    Map,
    /// [`crate::io::Columns::time_unit`] (as `TimeUnit::parse` reads it).
    TimeUnit,
    /// [`crate::PathOptions::heading_unit`]: the unit of a file's heading.
    HeadingUnit,
    /// [`crate::retime::RetimeOptions::margin`].
    Margin,
    /// [`crate::retime::RetimeOptions::rate`].
    RetimeRate,
    /// [`crate::retime::PlannerLimits::max_velocity`].
    MaxVelocity,
    /// [`crate::retime::PlannerLimits::max_acceleration`].
    MaxAcceleration,
    /// [`crate::retime::PlannerLimits::max_angular_velocity`].
    MaxAngularVelocity,
    /// [`crate::retime::PlannerLimits::max_angular_acceleration`].
    MaxAngularAcceleration,
    /// [`crate::retime::RetimeOptions::start_speed`].
    StartSpeed,
    /// [`crate::retime::RetimeOptions::end_speed`].
    EndSpeed,
    /// [`crate::tools::generate::PathSpec::duration`].
    Duration,
    /// [`crate::tools::generate::PathSpec::rate`].
    GenRate,
    /// `length` of [`crate::tools::generate::Shape::Line`].
    Length,
    /// `radius` of a circle or lemniscate [`crate::tools::generate::Shape`].
    Radius,
    /// `turns` of [`crate::tools::generate::Shape::Spin`].
    Turns,
    /// The points of [`crate::tools::generate::Waypoints::new`].
    Points,
    /// `angle` of [`crate::tools::generate::Shape::Line`].
    Angle,
    /// The `columns` that [`crate::tools::diff::compare`] compares (shown as `diff::columns`).
    DiffColumns,
    /// [`crate::tools::diff::DiffOptions::column_tolerances`]: columns with their own
    /// tolerance.
    DiffTolerances,
}

impl Field {
    /// Every field, for callers that map each one (and for tests that they do).
    pub const ALL: &'static [Field] = &[
        Field::Window,
        Field::Order,
        Field::Standstill,
        Field::EmitElectrical,
        Field::EmitLoads,
        Field::Delimiter,
        Field::Map,
        Field::TimeUnit,
        Field::HeadingUnit,
        Field::Margin,
        Field::RetimeRate,
        Field::MaxVelocity,
        Field::MaxAcceleration,
        Field::MaxAngularVelocity,
        Field::MaxAngularAcceleration,
        Field::StartSpeed,
        Field::EndSpeed,
        Field::Duration,
        Field::GenRate,
        Field::Length,
        Field::Radius,
        Field::Turns,
        Field::Points,
        Field::Angle,
        Field::DiffColumns,
        Field::DiffTolerances,
    ];

    /// The struct (or function) the field belongs to: `RetimeOptions`.
    pub fn owner(self) -> &'static str {
        match self {
            Field::Window | Field::Order => "Stencil",
            Field::Standstill | Field::Delimiter => "Options",
            Field::EmitElectrical | Field::EmitLoads => "Emit",
            Field::Map | Field::TimeUnit => "Columns",
            Field::HeadingUnit => "PathOptions",
            Field::Margin | Field::RetimeRate | Field::StartSpeed | Field::EndSpeed => {
                "RetimeOptions"
            }
            Field::MaxVelocity
            | Field::MaxAcceleration
            | Field::MaxAngularVelocity
            | Field::MaxAngularAcceleration => "PlannerLimits",
            Field::Duration | Field::GenRate => "PathSpec",
            Field::Length | Field::Radius | Field::Turns | Field::Angle => "Shape",
            Field::Points => "Waypoints",
            Field::DiffColumns | Field::DiffTolerances => "diff",
        }
    }

    /// The field's own name: `margin`.
    pub fn name(self) -> &'static str {
        match self {
            Field::Window => "window",
            Field::Order => "order",
            Field::Standstill => "standstill",
            Field::EmitElectrical => "electrical",
            Field::EmitLoads => "loads",
            Field::Delimiter => "delimiter",
            Field::Map => "map",
            Field::TimeUnit => "time_unit",
            Field::HeadingUnit => "heading_unit",
            Field::Margin => "margin",
            Field::RetimeRate | Field::GenRate => "rate",
            Field::Duration => "duration",
            Field::MaxVelocity => "max_velocity",
            Field::MaxAcceleration => "max_acceleration",
            Field::MaxAngularVelocity => "max_angular_velocity",
            Field::MaxAngularAcceleration => "max_angular_acceleration",
            Field::StartSpeed => "start_speed",
            Field::EndSpeed => "end_speed",
            Field::Length => "length",
            Field::Radius => "radius",
            Field::Turns => "turns",
            Field::Points => "points",
            Field::Angle => "angle",
            Field::DiffColumns => "columns",
            Field::DiffTolerances => "column_tolerances",
        }
    }
}

impl fmt::Display for Field {
    /// `RetimeOptions::margin`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}::{}", self.owner(), self.name())
    }
}
