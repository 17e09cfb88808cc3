//! The I/O floor of `omnidrive convert` (issue 4): reads the same pose CSV with the csv crate,
//! parses the four numbers of each row, and writes 9 shortest-form numbers per row (ryu), with
//! no physics. Usage: `io_floor IN.csv OUT.csv`.

use std::fs::File;
use std::io::{BufWriter, Write};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let mut reader = csv::ReaderBuilder::new().from_reader(File::open(&args[1])?);
    let mut out = BufWriter::with_capacity(1 << 16, File::create(&args[2])?);
    out.write_all(b"t,a,b,c,d,e,f,g,h\n")?;
    let mut record = csv::ByteRecord::new();
    let mut buf = ryu::Buffer::new();
    let mut line = Vec::with_capacity(256);
    while reader.read_byte_record(&mut record)? {
        let mut v = [0.0f64; 4];
        for (k, slot) in v.iter_mut().enumerate() {
            *slot = std::str::from_utf8(&record[k])?.parse()?;
        }
        // Nine outputs from the four inputs, no physics.
        let row = [
            v[0],
            v[1],
            v[2],
            v[3],
            v[1] + v[2],
            v[2] - v[3],
            v[1] * v[3],
            v[0] * 0.5,
            v[3] + 1.0,
        ];
        line.clear();
        for (k, x) in row.iter().enumerate() {
            if k > 0 {
                line.push(b',');
            }
            line.extend_from_slice(buf.format(*x).as_bytes());
        }
        line.push(b'\n');
        out.write_all(&line)?;
    }
    out.flush()?;
    Ok(())
}
