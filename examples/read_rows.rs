//! Reading alone (issue 23): the rows of a CSV file, or of a WPILib data log through the same
//! reader a command uses (the log's first pass, its records decoded and aligned on the
//! clock's times as they are read), every number taken as a command takes it, nothing
//! converted or written. Prints the rows, the sum of their numbers (the same from both, so
//! that the reading cannot be skipped and the two can be compared) and the seconds taken.
//!
//!   read_rows csv FILE.csv
//!   read_rows log FILE.wpilog ours=/Entry,ours=/Entry,…

use std::fs::File;

use omnidrive::io::{Columns, CsvIn, Record, Source};
use omnidrive::log::{AlignOptions, Want, wpilog};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: read_rows csv FILE.csv | read_rows log FILE.wpilog ours=/Entry,…";
    let start = std::time::Instant::now();
    let (rows, sum) = match args.get(1).map(String::as_str) {
        Some("csv") => {
            let file = File::open(args.get(2).ok_or(usage)?)?;
            sum_of(file.open_rows(b',', &Columns::default())?)?
        }
        Some("log") => {
            let file = File::open(args.get(2).ok_or(usage)?)?;
            // SAFETY: the map is only read; the file is not changed while it is.
            let bytes = unsafe { memmap2::Mmap::map(&file)? };
            let wants: Vec<Want> = args
                .get(3)
                .ok_or(usage)?
                .split(',')
                .map(|pair| {
                    let (ours, signal) = pair.split_once('=').ok_or(usage)?;
                    Ok(Want::new(ours, signal))
                })
                .collect::<Result<_, &str>>()?;
            let streamed =
                wpilog::stream(bytes, &wants, &AlignOptions::default(), Box::new(|_| {}))?;
            sum_of(streamed.table.open_rows(b',', &Columns::default())?)?
        }
        _ => return Err(usage.into()),
    };
    let seconds = start.elapsed().as_secs_f64();
    println!("{rows} rows, sum {sum:.6e}, {seconds:.3} s");
    Ok(())
}

/// The rows read and the sum of every number in them.
fn sum_of<R: std::io::Read>(mut rows: CsvIn<R>) -> Result<(u64, f64), Box<dyn std::error::Error>> {
    let labels: Vec<String> = rows.labels().to_vec();
    let mut record = Record::default();
    let (mut count, mut sum) = (0, 0.0);
    while let Some(line) = rows.next_record(&mut record)? {
        for (k, label) in labels.iter().enumerate() {
            sum += record.number(k, line, label)?;
        }
        count += 1;
    }
    Ok((count, sum))
}
