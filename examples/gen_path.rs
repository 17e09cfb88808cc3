//! Writes a smooth, turning path of N samples at 100 Hz to standard output, for the benchmark
//! (`scripts/bench.sh`). Usage: `gen_path N [pose|twist|body|jittered]` (default pose);
//! `jittered` is the pose form on a non-uniform grid (each time moved by up to 0.3 of a step).

use std::io::{BufWriter, Write};

fn main() -> std::io::Result<()> {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1_000_000);
    let form = std::env::args().nth(2).unwrap_or_else(|| "pose".into());
    let mut out = BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    match form.as_str() {
        "twist" => writeln!(out, "t,vx,vy,omega")?,
        "body" => writeln!(out, "t,vx_body,vy_body,omega")?,
        _ => writeln!(out, "t,x,y,phi")?,
    }
    let mut buf = ryu::Buffer::new();
    for k in 0..n {
        let t = if form == "jittered" {
            (k as f64 + 0.3 * (1.7 * k as f64).sin()) * 0.01
        } else {
            k as f64 * 0.01
        };
        // A wandering figure-eight with a slowly turning heading.
        let x = 3.0 * (0.05 * t).sin();
        let y = 1.5 * (0.1 * t).sin();
        let phi = 0.8 * (0.03 * t).sin() + 0.001 * t;
        let row = match form.as_str() {
            "twist" | "body" => [
                t,
                0.15 * (0.05 * t).cos(),
                0.15 * (0.1 * t).cos(),
                0.024 * (0.03 * t).cos() + 0.001,
            ],
            _ => [t, x, y, phi],
        };
        for (i, v) in row.into_iter().enumerate() {
            if i > 0 {
                out.write_all(b",")?;
            }
            out.write_all(buf.format(v).as_bytes())?;
        }
        out.write_all(b"\n")?;
    }
    out.flush()
}
