//! CSV in and out: the one reader ([`csv_in`]) and the one writer ([`csv_out`]) of the crate,
//! the columns of a converted file ([`schema`]), and reading on a second thread ([`pipeline`]).

pub mod column_map;
pub mod csv_in;
pub mod csv_out;
mod line_ends;
pub mod pipeline;
mod records;
pub mod schema;
pub mod suggest;

pub use column_map::{Columns, TimeUnit};
pub use csv_in::{CsvIn, Record, parse_cell, parse_number};
pub use csv_out::RowWriter;
pub use schema::WheelGroup;
