//! Rows that are numbers already (a log's signals on one clock): read by every command as it
//! reads a CSV file, through [`super::CsvIn`], without going through text. A table holds its
//! columns whole, or asks a producer for its rows in batches as they are read (a log decoded
//! while the command already converts its first rows: [`Table::streamed`]).

use crate::error::Result;

/// Batches of rows from a producer, each row-major (a row's numbers one after another, as
/// many as the table has names); an error ends them.
pub(crate) trait Batches: Send {
    /// The next batch, made now; None after the last.
    fn next(&mut self) -> Option<Result<Vec<f64>>>;
}

/// Named columns of numbers, all of one length; or named rows still arriving.
#[derive(Debug, Default)]
pub struct Table {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    /// The rows' batches, for a streamed table (its `columns` stay empty).
    stream: Option<Stream>,
}

impl std::fmt::Debug for Stream {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Stream")
            .field("batch", &self.batch.len())
            .field("at", &self.at)
            .finish_non_exhaustive()
    }
}

/// Where a streamed table's reading is.
struct Stream {
    batches: Box<dyn Batches>,
    /// The batch being read, and the next row's first number in it.
    batch: Vec<f64>,
    at: usize,
}

impl Table {
    /// A table of `columns` named `names`; every column has the same length.
    pub fn new(names: Vec<String>, columns: Vec<Vec<f64>>) -> Table {
        assert_eq!(names.len(), columns.len(), "a name per column");
        assert!(
            columns.windows(2).all(|w| w[0].len() == w[1].len()),
            "columns of one length"
        );
        Table {
            names,
            columns,
            stream: None,
        }
    }

    /// A table whose rows come from `batches` (read once, in order, by [`super::CsvIn`]).
    pub(crate) fn streamed(names: Vec<String>, batches: Box<dyn Batches>) -> Table {
        Table {
            names,
            columns: Vec::new(),
            stream: Some(Stream {
                batches,
                batch: Vec::new(),
                at: 0,
            }),
        }
    }

    /// The column names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The columns (none for a streamed table: its rows are read once, as they arrive).
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// The names and the columns, moved out.
    pub fn into_parts(self) -> (Vec<String>, Vec<Vec<f64>>) {
        (self.names, self.columns)
    }

    /// The number of rows (of a streamed table: those not yet read are not counted).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Row `row` (the rows are read in order, each once) into `out`, one number per name;
    /// false after the last row. A streamed table waits for its producer, and gives the error
    /// that ended its batches.
    #[inline]
    pub(crate) fn read_row(&mut self, row: usize, out: &mut [f64]) -> Result<bool> {
        let Some(stream) = &mut self.stream else {
            if row >= self.rows() {
                return Ok(false);
            }
            for (slot, column) in out.iter_mut().zip(&self.columns) {
                *slot = column[row];
            }
            return Ok(true);
        };
        let width = out.len();
        while stream.at + width > stream.batch.len() {
            match stream.batches.next() {
                Some(batch) => {
                    stream.batch = batch?;
                    stream.at = 0;
                }
                // The producer is done.
                None => return Ok(false),
            }
        }
        out.copy_from_slice(&stream.batch[stream.at..stream.at + width]);
        stream.at += width;
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tools::odometry::{Odometry, OdometryOptions};
    use crate::{Converter, Options, Robot};

    const KIWI: &str = "model: omni
angle_unit: deg
mass: 3
wheels:
  - {name: a, radius: 0.05, distance: 0.2, alpha: 90, theta: 0}
  - {name: b, radius: 0.05, distance: 0.2, alpha: 210, theta: 120}
  - {name: c, radius: 0.05, distance: 0.2, alpha: 330, theta: 240}
";

    /// The table and the CSV text of the same numbers (Rust prints a double's shortest text
    /// that reads back as the same double).
    fn both(names: &[&str], rows: &[Vec<f64>]) -> (Table, String) {
        let columns = (0..names.len())
            .map(|c| rows.iter().map(|r| r[c]).collect())
            .collect();
        let table = Table::new(names.iter().map(|n| n.to_string()).collect(), columns);
        let mut text = names.join(",") + "\n";
        for r in rows {
            let cells: Vec<String> = r.iter().map(f64::to_string).collect();
            text += &(cells.join(",") + "\n");
        }
        (table, text)
    }

    proptest::proptest! {
        /// A table converts, and drives odometry, to the very bytes its numbers give as text.
        #[test]
        fn a_table_reads_as_the_text_of_its_numbers(
            steps in proptest::collection::vec((0.001f64..0.1, -1.0f64..1.0, -1.0f64..1.0, -3.0f64..3.0), 8..40),
        ) {
            let robot = Robot::from_yaml(KIWI).unwrap();
            let mut t = 0.0;
            let rows: Vec<Vec<f64>> = steps.iter().map(|&(dt, x, y, phi)| { t += dt; vec![t, x, y, phi] }).collect();
            let (table, text) = both(&["t", "x", "y", "phi"], &rows);
            let converter = Converter::new(&robot, Options::default()).unwrap();
            let (mut a, mut b) = (Vec::new(), Vec::new());
            converter.run(table, &mut a).unwrap();
            converter.run(text.as_bytes(), &mut b).unwrap();
            proptest::prop_assert_eq!(&a, &b);
            proptest::prop_assert!(a.len() > 100);

            let wheels: Vec<Vec<f64>> = rows.iter().map(|r| vec![r[0], r[1] * 9.0, r[2] * 7.0, r[3], r[1] + r[3]]).collect();
            let (table, text) = both(&["t", "pos_a", "pos_b", "pos_c", "gyro"], &wheels);
            let odometry = Odometry::new(&robot);
            let (mut a, mut b) = (Vec::new(), Vec::new());
            odometry.run(table, &mut a, &OdometryOptions::default()).unwrap();
            odometry.run(text.as_bytes(), &mut b, &OdometryOptions::default()).unwrap();
            proptest::prop_assert_eq!(&a, &b);
        }
    }

    #[test]
    fn a_tables_bad_number_is_located_at_its_row() {
        let rows = [0.0, 0.1, 0.2].map(|t| vec![t, 0.0, 0.0, 0.0]);
        let (mut table, _) = both(&["t", "x", "y", "phi"], &rows);
        table.columns[2][1] = f64::NAN;
        let robot = Robot::from_yaml(KIWI).unwrap();
        let e = Converter::new(&robot, Options::default())
            .unwrap()
            .run(table, Vec::new())
            .unwrap_err()
            .to_string();
        assert_eq!(e, "line 3, column 'y': \"NaN\" is not a finite number");
    }
}
