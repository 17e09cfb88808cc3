//! The robot description file (SPEC 4.1), exactly as written on disk.
//!
//! These are plain serde types: every key optional where the file may omit it, angles in the
//! file's unit; the setters fill them in code for [`crate::Robot::builder`].
//! [`crate::Robot`] is built from them by `TryFrom` (in `build`), which validates
//! every value and converts the three dialects into the one wheel model; the math never sees
//! this module. This is the only place that knows the file is YAML.

use serde::Deserialize;

use super::dialect::ModelKind;
use crate::error::{Error, Result, num};

/// Parses a robot file's text into its schema; serde_yaml's message and location are kept.
pub fn parse(text: &str) -> Result<RobotSpec> {
    if text.trim().is_empty() {
        return Err(Error::Yaml {
            message: "empty file: expected a robot description (YAML mapping)".into(),
            line: None,
            column: None,
        });
    }
    if let Some(line) = too_deep(text) {
        return Err(Error::Yaml {
            message: format!(
                "nested deeper than {MAX_DEPTH} levels at line {line} (a robot file needs about 5)"
            ),
            line: Some(line),
            column: None,
        });
    }
    serde_yaml::from_str(text).map_err(|e| {
        let location = e.location();
        Error::Yaml {
            message: e.to_string(),
            line: location.as_ref().map(|l| l.line()),
            column: location.as_ref().map(|l| l.column()),
        }
    })
}

/// The deepest nesting of mappings, sequences and flow collections a robot file may have
/// (it needs about 5). Deeper files are refused before parsing: the YAML parser's time grows
/// steeply with depth (100 000 levels took over a minute).
pub const MAX_DEPTH: usize = 32;

/// The first line where `text` nests deeper than [`MAX_DEPTH`], by a scan that does not parse:
/// block levels by indentation and `- ` entries, flow levels by brackets outside quotes and
/// comments. It may overcount odd plain scalars (`a[b`), never undercount real nesting.
fn too_deep(text: &str) -> Option<usize> {
    let mut flow = 0usize;
    let mut indents: Vec<usize> = Vec::new();
    for (k, line) in text.split(['\n', '\r']).enumerate() {
        let bytes = line.as_bytes();
        let mut i = 0;
        let mut block = 0;
        if flow == 0 {
            let indent = bytes.iter().take_while(|&&b| b == b' ').count();
            if bytes[indent..].is_empty() || bytes[indent] == b'#' {
                continue;
            }
            while indents.last().is_some_and(|&d| d > indent) {
                indents.pop();
            }
            if indents.last() != Some(&indent) {
                indents.push(indent);
            }
            i = indent;
            let mut dashes = 0;
            while bytes.get(i) == Some(&b'-') && bytes.get(i + 1).is_none_or(|&b| b == b' ') {
                dashes += 1;
                i += 1;
                while bytes.get(i) == Some(&b' ') {
                    i += 1;
                }
            }
            block = indents.len() + dashes;
        }
        let mut deepest = flow;
        let mut token_start = true;
        while i < bytes.len() {
            let b = bytes[i];
            match b {
                b'#' if token_start => break,
                b'"' | b'\'' if token_start => {
                    // Skip the quoted scalar (to the end of the line if it goes on).
                    i += 1;
                    while i < bytes.len() && bytes[i] != b {
                        i += if b == b'"' && bytes[i] == b'\\' { 2 } else { 1 };
                    }
                }
                b'[' | b'{' => {
                    flow += 1;
                    deepest = deepest.max(flow);
                }
                b']' | b'}' => flow = flow.saturating_sub(1),
                _ => {}
            }
            token_start = matches!(b, b' ' | b'\t' | b'[' | b'{' | b',' | b':');
            i += 1;
        }
        if block + deepest > MAX_DEPTH {
            return Some(k + 1);
        }
    }
    None
}

/// Numbers of the robot file: the YAML parser reads a number too large for f64 (`1e400`) as a
/// string, which would be reported as a string where a number belongs; this says it is out
/// of range instead. Strings are never accepted as numbers.
mod number {
    use serde::de::{self, Deserialize, Deserializer, Visitor};

    struct Number(f64);

    impl<'de> Deserialize<'de> for Number {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_any(NumberVisitor).map(Number)
        }
    }

    struct NumberVisitor;

    impl Visitor<'_> for NumberVisitor {
        type Value = f64;

        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a number")
        }

        fn visit_f64<E>(self, v: f64) -> Result<f64, E> {
            Ok(v)
        }

        fn visit_i64<E>(self, v: i64) -> Result<f64, E> {
            Ok(v as f64)
        }

        fn visit_u64<E>(self, v: u64) -> Result<f64, E> {
            Ok(v as f64)
        }

        // Integers beyond 64 bits (serde_yaml hands them over as 128-bit ones): the nearest
        // f64, which the key's own check then judges by its value.
        fn visit_i128<E>(self, v: i128) -> Result<f64, E> {
            Ok(v as f64)
        }

        fn visit_u128<E>(self, v: u128) -> Result<f64, E> {
            Ok(v as f64)
        }

        fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
            let looks_infinite = v.to_ascii_lowercase().contains("inf");
            match v.trim().parse::<f64>() {
                Ok(x) if x.is_infinite() && !looks_infinite => Err(E::custom(format!(
                    "{v} is out of range (a number's magnitude must be below about 1.8e308)"
                ))),
                _ => Err(E::invalid_type(de::Unexpected::Str(v), &self)),
            }
        }
    }

    /// A number written as a string: always an error, saying why (out of range, or a string).
    pub fn from_str<E: de::Error>(v: &str) -> Result<f64, E> {
        NumberVisitor.visit_str(v)
    }

    /// An optional number.
    pub fn opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Ok(Option::<Number>::deserialize(d)?.map(|n| n.0))
    }

    /// An optional pair of numbers `[a, b]`.
    pub fn opt_pair<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
        Ok(Option::<[Number; 2]>::deserialize(d)?.map(|[a, b]| [a.0, b.0]))
    }
}

/// Unit of every angle in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum AngleUnit {
    /// Degrees.
    Deg,
    /// Radians (the default).
    #[default]
    Rad,
}

impl AngleUnit {
    /// Converts an angle in this unit to radians.
    pub fn to_rad(self, angle: f64) -> f64 {
        match self {
            AngleUnit::Deg => angle.to_radians(),
            AngleUnit::Rad => angle,
        }
    }

    /// A right angle in this unit.
    pub fn right_angle(self) -> f64 {
        match self {
            AngleUnit::Deg => 90.0,
            AngleUnit::Rad => std::f64::consts::FRAC_PI_2,
        }
    }
}

/// The whole robot file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct RobotSpec {
    /// Free-form robot name.
    pub name: Option<String>,
    /// Wheel dialect.
    pub model: ModelKind,
    /// Unit of all angles, default radians.
    #[serde(default)]
    pub angle_unit: AngleUnit,
    /// Cart mass M, kg. Without it only kinematics is computed.
    #[serde(default, deserialize_with = "number::opt")]
    pub mass: Option<f64>,
    /// Cart moment of inertia J_r, kg·m²; default ½·M·max R_i².
    #[serde(default, deserialize_with = "number::opt")]
    pub inertia: Option<f64>,
    /// Rolling resistance η, metres; default 0.
    #[serde(default, deserialize_with = "number::opt")]
    pub rolling_resistance: Option<f64>,
    /// Gravity g, m/s²; default 9.80665.
    #[serde(default, deserialize_with = "number::opt")]
    pub gravity: Option<f64>,
    /// Every wheel's motor, unless the wheel gives its own (SPEC 8).
    pub motor: Option<MotorSpec>,
    /// The battery (SPEC 8, 12): a number (V_b at the motor controllers, V) or a map with
    /// its resistance and brownout; default each motor's nominal voltage, no sag.
    #[serde(default)]
    pub battery: Option<BatterySpec>,
    /// Friction coefficient μ of the treads or rollers on the floor (SPEC 9).
    #[serde(default, deserialize_with = "number::opt")]
    pub wheel_friction: Option<f64>,
    /// Centre of mass [c_x, c_y] in the body frame, m from the path's reference point.
    #[serde(default, deserialize_with = "number::opt_pair")]
    pub center_of_mass: Option<[f64; 2]>,
    /// Height h of the centre of mass above the floor, m.
    #[serde(default, deserialize_with = "number::opt")]
    pub com_height: Option<f64>,
    /// mecanum: distance between the front and rear axles, m.
    #[serde(default, deserialize_with = "number::opt")]
    pub wheelbase: Option<f64>,
    /// mecanum: distance between the left and right wheels' contact points, m.
    #[serde(default, deserialize_with = "number::opt")]
    pub track: Option<f64>,
    /// mecanum, omni_ring: every wheel's radius, m.
    #[serde(default, deserialize_with = "number::opt")]
    pub radius: Option<f64>,
    /// omni_ring: number of wheels, an integer ≥ 3.
    #[serde(default, deserialize_with = "number::opt")]
    pub wheel_count: Option<f64>,
    /// omni_ring: distance from the centre to every wheel's contact point, m.
    #[serde(default, deserialize_with = "number::opt")]
    pub robot_radius: Option<f64>,
    /// omni_ring: angle of the first wheel from the body x axis, counter-clockwise; default 0.
    #[serde(default, deserialize_with = "number::opt")]
    pub wheel_offset: Option<f64>,
    /// The wheels, N ≥ 3 (for mecanum and omni_ring optional: only names, inertia, limits
    /// and motors).
    #[serde(default)]
    pub wheels: Vec<WheelSpec>,
}

impl RobotSpec {
    /// A robot of dialect `model` with nothing else given: angles in radians, no wheels.
    pub fn new(model: ModelKind) -> Self {
        RobotSpec {
            name: None,
            model,
            angle_unit: AngleUnit::default(),
            mass: None,
            inertia: None,
            rolling_resistance: None,
            gravity: None,
            motor: None,
            battery: None,
            wheel_friction: None,
            center_of_mass: None,
            com_height: None,
            wheelbase: None,
            track: None,
            radius: None,
            wheel_count: None,
            robot_radius: None,
            wheel_offset: None,
            wheels: Vec::new(),
        }
    }
}

/// `battery:` as written: a number (V_b alone, no sag) or a map (SPEC 12).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum BatterySpec {
    /// `battery: 12.0`: the voltage every motor may use.
    Volts(f64),
    /// `battery: {voltage, resistance, brownout}`.
    Map(BatteryMapSpec),
}

/// The keys of `battery:` as a map.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct BatteryMapSpec {
    /// V_b, the open-circuit voltage, V (required).
    #[serde(default, deserialize_with = "number::opt")]
    pub voltage: Option<f64>,
    /// R_b: battery, leads and breaker, Ω; default 0.
    #[serde(default, deserialize_with = "number::opt")]
    pub resistance: Option<f64>,
    /// The bus voltage below which the controller browns out, V; optional.
    #[serde(default, deserialize_with = "number::opt")]
    pub brownout: Option<f64>,
}

impl BatteryMapSpec {
    /// A battery of open-circuit voltage `voltage` and resistance `resistance`, no brownout.
    pub fn new(voltage: f64, resistance: f64) -> Self {
        BatteryMapSpec {
            voltage: Some(voltage),
            resistance: Some(resistance),
            brownout: None,
        }
    }

    /// The bus voltage below which the controller browns out, V.
    pub fn brownout(mut self, volts: f64) -> Self {
        self.brownout = Some(volts);
        self
    }
}

impl<'de> Deserialize<'de> for BatterySpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(BatteryVisitor)
    }
}

/// A number as [`number`] reads one, or a map of [`BatteryMapSpec`]'s keys (whose unknown
/// keys serde names beside the known ones).
struct BatteryVisitor;

impl<'de> serde::de::Visitor<'de> for BatteryVisitor {
    type Value = BatterySpec;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a number (volts) or a map of voltage, resistance, brownout")
    }

    fn visit_f64<E>(self, v: f64) -> std::result::Result<BatterySpec, E> {
        Ok(BatterySpec::Volts(v))
    }

    fn visit_i64<E>(self, v: i64) -> std::result::Result<BatterySpec, E> {
        Ok(BatterySpec::Volts(v as f64))
    }

    fn visit_u64<E>(self, v: u64) -> std::result::Result<BatterySpec, E> {
        Ok(BatterySpec::Volts(v as f64))
    }

    fn visit_i128<E>(self, v: i128) -> std::result::Result<BatterySpec, E> {
        Ok(BatterySpec::Volts(v as f64))
    }

    fn visit_u128<E>(self, v: u128) -> std::result::Result<BatterySpec, E> {
        Ok(BatterySpec::Volts(v as f64))
    }

    fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<BatterySpec, E> {
        number::from_str(v).map(BatterySpec::Volts)
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        map: A,
    ) -> std::result::Result<BatterySpec, A::Error> {
        BatteryMapSpec::deserialize(serde::de::value::MapAccessDeserializer::new(map))
            .map(BatterySpec::Map)
    }
}

impl From<f64> for BatterySpec {
    fn from(volts: f64) -> Self {
        BatterySpec::Volts(volts)
    }
}

impl From<BatteryMapSpec> for BatterySpec {
    fn from(map: BatteryMapSpec) -> Self {
        BatterySpec::Map(map)
    }
}

/// Setters of optional keys for building a spec in code, each named as its key.
macro_rules! keys {
    ($($(#[$doc:meta])* $key:ident: $ty:ty;)*) => {$(
        $(#[$doc])*
        pub fn $key(mut self, value: $ty) -> Self {
            self.$key = Some(value);
            self
        }
    )*};
}

/// A DC motor behind a gearbox (SPEC 8), as written in the file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct MotorSpec {
    /// A preset name of the table, or `custom`.
    #[serde(rename = "type")]
    pub kind: Option<String>,
    /// Motors geared to the wheel; a positive integer, default 1.
    #[serde(default, deserialize_with = "number::opt")]
    pub count: Option<f64>,
    /// G, motor turns per wheel turn, > 0.
    #[serde(default, deserialize_with = "number::opt")]
    pub gear_ratio: Option<f64>,
    /// Gearbox efficiency η_g in (0, 1]; default 1.
    #[serde(default, deserialize_with = "number::opt")]
    pub efficiency: Option<f64>,
    /// Current limit per motor, A.
    #[serde(default, deserialize_with = "number::opt")]
    pub current_limit: Option<f64>,
    /// Supply current limit per motor, A: what its controller may draw from the bus (SPEC 12).
    #[serde(default, deserialize_with = "number::opt")]
    pub supply_current_limit: Option<f64>,
    /// custom: stall torque, N·m.
    #[serde(default, deserialize_with = "number::opt")]
    pub stall_torque: Option<f64>,
    /// custom: stall current, A.
    #[serde(default, deserialize_with = "number::opt")]
    pub stall_current: Option<f64>,
    /// custom: free current, A.
    #[serde(default, deserialize_with = "number::opt")]
    pub free_current: Option<f64>,
    /// custom: free speed, rpm.
    #[serde(default, deserialize_with = "number::opt")]
    pub free_speed: Option<f64>,
    /// custom: nominal voltage, V.
    #[serde(default, deserialize_with = "number::opt")]
    pub nominal_voltage: Option<f64>,
}

/// One wheel as written in the file; which keys are allowed depends on the model.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct WheelSpec {
    /// Name used in column names; default "1".."N".
    pub name: Option<String>,
    /// Radius r_i, m.
    #[serde(default, deserialize_with = "number::opt")]
    pub radius: Option<f64>,
    /// omni, roller: distance R_i from the centre, m.
    #[serde(default, deserialize_with = "number::opt")]
    pub distance: Option<f64>,
    /// omni: ∠(y_l, y_w,i); roller: ∠(E_x, R_i).
    #[serde(default, deserialize_with = "number::opt")]
    pub alpha: Option<f64>,
    /// omni: ∠(y_l, R_i).
    #[serde(default, deserialize_with = "number::opt")]
    pub theta: Option<f64>,
    /// roller: ∠(tangent, roller axis).
    #[serde(default, deserialize_with = "number::opt")]
    pub delta: Option<f64>,
    /// general: contact point [x, y] in the body frame, m.
    #[serde(default, deserialize_with = "number::opt_pair")]
    pub position: Option<[f64; 2]>,
    /// general: rolling direction β_i from the body x axis.
    #[serde(default, deserialize_with = "number::opt")]
    pub direction: Option<f64>,
    /// general: roller angle δ_i, default 0.
    #[serde(default, deserialize_with = "number::opt")]
    pub roller: Option<f64>,
    /// Wheel-and-rotor inertia J_w,i, kg·m²; default 0.
    #[serde(default, deserialize_with = "number::opt")]
    pub inertia: Option<f64>,
    /// Motor speed limit, rad/s (> 0); optional.
    #[serde(default, deserialize_with = "number::opt")]
    pub max_speed: Option<f64>,
    /// Motor torque limit, N·m (> 0); optional.
    #[serde(default, deserialize_with = "number::opt")]
    pub max_torque: Option<f64>,
    /// This wheel's motor, replacing the robot's `motor` whole.
    pub motor: Option<MotorSpec>,
}

impl MotorSpec {
    /// A motor of preset `kind` (or `custom`, whose datasheet keys are then required).
    pub fn new(kind: impl Into<String>) -> Self {
        MotorSpec {
            kind: Some(kind.into()),
            ..MotorSpec::default()
        }
    }

    keys! {
        /// Motors geared to the wheel (key `count`).
        count: f64;
        /// G, motor turns per wheel turn (key `gear_ratio`).
        gear_ratio: f64;
        /// Gearbox efficiency η_g (key `efficiency`).
        efficiency: f64;
        /// Current limit per motor, A (key `current_limit`).
        current_limit: f64;
        /// Supply current limit per motor, A (key `supply_current_limit`).
        supply_current_limit: f64;
        /// custom: stall torque, N·m.
        stall_torque: f64;
        /// custom: stall current, A.
        stall_current: f64;
        /// custom: free current, A.
        free_current: f64;
        /// custom: free speed, rpm.
        free_speed: f64;
        /// custom: nominal voltage, V.
        nominal_voltage: f64;
    }
}

impl WheelSpec {
    /// An omni wheel (`model: omni`): radius r, distance R, angles α and θ.
    pub fn omni(radius: f64, distance: f64, alpha: f64, theta: f64) -> Self {
        WheelSpec {
            radius: Some(radius),
            distance: Some(distance),
            alpha: Some(alpha),
            theta: Some(theta),
            ..WheelSpec::default()
        }
    }

    /// A roller wheel (`model: roller`): radius r, distance R, angles α and δ.
    pub fn roller_wheel(radius: f64, distance: f64, alpha: f64, delta: f64) -> Self {
        WheelSpec {
            radius: Some(radius),
            distance: Some(distance),
            alpha: Some(alpha),
            delta: Some(delta),
            ..WheelSpec::default()
        }
    }

    /// A general wheel (`model: general`): radius, contact point and rolling direction; its
    /// roller angle by [`WheelSpec::roller`] (default 0).
    pub fn general(radius: f64, position: [f64; 2], direction: f64) -> Self {
        WheelSpec {
            radius: Some(radius),
            position: Some(position),
            direction: Some(direction),
            ..WheelSpec::default()
        }
    }

    /// The wheel's name, used in column names.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }

    /// The wheel's own motor, replacing the robot's: its keys, or a built
    /// [`crate::model::Motor`].
    pub fn motor(mut self, motor: impl Into<MotorSpec>) -> Self {
        self.motor = Some(motor.into());
        self
    }

    keys! {
        /// general: roller angle δ_i.
        roller: f64;
        /// Wheel-and-rotor inertia J_w,i, kg·m².
        inertia: f64;
        /// Motor speed limit, rad/s.
        max_speed: f64;
        /// Motor torque limit, N·m.
        max_torque: f64;
    }

    /// The geometry keys of a wheel as written, angles with their unit.
    pub(crate) fn as_written(&self, unit: AngleUnit) -> String {
        let angle = |v: f64| match unit {
            AngleUnit::Deg => format!("{}°", num(v)),
            AngleUnit::Rad => format!("{} rad", num(v)),
        };
        let mut parts = Vec::new();
        if let Some(d) = self.distance {
            parts.push(format!("distance {} m", num(d)));
        }
        if let Some([x, y]) = self.position {
            parts.push(format!("position [{}, {}] m", num(x), num(y)));
        }
        for (key, v) in self.angles() {
            if let Some(v) = v {
                parts.push(format!("{key} {}", angle(v)));
            }
        }
        parts.join(", ")
    }

    /// The wheel's angle keys, in the file's unit, with their names.
    pub(crate) fn angles(&self) -> [(&'static str, Option<f64>); 5] {
        [
            ("alpha", self.alpha),
            ("theta", self.theta),
            ("delta", self.delta),
            ("direction", self.direction),
            ("roller", self.roller),
        ]
    }

    /// The dialect keys that are present, with their names.
    pub(crate) fn dialect_keys(&self) -> [(&'static str, bool); 7] {
        [
            ("distance", self.distance.is_some()),
            ("alpha", self.alpha.is_some()),
            ("theta", self.theta.is_some()),
            ("delta", self.delta.is_some()),
            ("position", self.position.is_some()),
            ("direction", self.direction.is_some()),
            ("roller", self.roller.is_some()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_measured_without_parsing() {
        let ok = "model: omni\nwheels:\n  - {radius: 0.05, position: [1, 2]}\n    # [[[[ comment\n  - name: \"[[[[\"\n";
        assert_eq!(too_deep(ok), None);
        let flow = format!("a: {}", "[".repeat(MAX_DEPTH + 1));
        assert_eq!(too_deep(&flow), Some(1));
        let dashes = format!("a:\n{}x\n", "- ".repeat(MAX_DEPTH + 1));
        assert_eq!(too_deep(&dashes), Some(2));
        let block: String = (0..=MAX_DEPTH)
            .map(|k| format!("{}k:\n", " ".repeat(k)))
            .collect();
        assert_eq!(too_deep(&block), Some(MAX_DEPTH + 1));
    }
}
