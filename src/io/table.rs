//! Rows that are numbers already (a log's signals on one clock): read by every command as it
//! reads a CSV file, through [`super::CsvIn`], without going through text.

/// Named columns of numbers, all of one length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Table {
    /// A table of `columns` named `names`; every column has the same length.
    pub fn new(names: Vec<String>, columns: Vec<Vec<f64>>) -> Table {
        assert_eq!(names.len(), columns.len(), "a name per column");
        assert!(
            columns.windows(2).all(|w| w[0].len() == w[1].len()),
            "columns of one length"
        );
        Table { names, columns }
    }

    /// The column names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The columns.
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// The number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
}
