//! `omnidrive retime`'s one-line summary.

use std::fmt;

use omnidrive::tools::retime::RetimeSummary;

/// The summary line on standard error.
pub struct RetimeLine<'a>(pub &'a RetimeSummary);

impl fmt::Display for RetimeLine<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = self.0;
        write!(
            f,
            "retime: {:.3} s (input {:.3} s; ",
            s.duration, s.input_duration
        )?;
        match s.uniform {
            Some(u) => write!(f, "uniform slowdown {u:.3} s)")?,
            None => write!(f, "no uniform slowdown keeps the limits)")?,
        }
        let binding: Vec<String> = s
            .binding
            .iter()
            .map(|(limit, share)| format!("{} {:.0} %", limit.name(), 100.0 * share))
            .collect();
        if binding.is_empty() {
            write!(f, "; no limit binds")?;
        } else {
            write!(
                f,
                "; a limit binds on {:.0} % of the path ({})",
                100.0 * s.bound,
                binding.join(", ")
            )?;
        }
        write!(
            f,
            "; highest {:.2} % of a limit; {} rows, {} repair rounds",
            100.0 * s.peak,
            s.rows,
            s.repairs
        )?;
        if s.dropped > 0 {
            write!(f, "; {} repeated poses dropped", s.dropped)?;
        }
        Ok(())
    }
}
