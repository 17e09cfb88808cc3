//! The battery as the robot file gives it (SPEC 8, 12): its open-circuit voltage V_b, its
//! resistance R_b (battery, leads and breaker; 0 when the file gives a number alone) and the
//! brownout voltage of the controller. The bus it feeds is [`crate::drive::battery`].

/// A validated battery: V_b > 0, R_b ≥ 0, 0 < brownout < V_b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Battery {
    /// V_b, V.
    pub(crate) voltage: f64,
    /// R_b, Ω.
    pub(crate) resistance: f64,
    /// The lowest bus voltage the controller stays up at, V.
    pub(crate) brownout: Option<f64>,
}

impl Battery {
    /// V_b, the open-circuit voltage, V.
    pub fn voltage(&self) -> f64 {
        self.voltage
    }

    /// R_b, Ω: the battery's, its leads' and its breaker's resistance together.
    pub fn resistance(&self) -> f64 {
        self.resistance
    }

    /// The bus voltage below which the controller browns out, V, if given.
    pub fn brownout(&self) -> Option<f64> {
        self.brownout
    }

    /// Whether the bus sags at all (R_b > 0).
    pub fn sags(&self) -> bool {
        self.resistance > 0.0
    }

    /// This battery without its resistance: the bus stays at V_b.
    pub fn stiff(self) -> Battery {
        Battery {
            resistance: 0.0,
            ..self
        }
    }
}
