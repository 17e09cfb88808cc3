//! CSV in and out: the one reader (`csv_in`) and the one writer (`csv_out`) of the crate,
//! the columns of a converted file ([`schema`]), and reading on a second thread (`pipeline`).

mod cell;
pub(crate) mod column_map;
pub(crate) mod csv_in;
pub(crate) mod csv_out;
mod epoch;
mod line_ends;
pub(crate) mod pipeline;
mod records;
pub mod schema;
mod shown;
pub(crate) mod suggest;
pub(crate) mod table;
mod time_origin;

pub use column_map::{Columns, TimeOrigin, TimeUnit};
pub use csv_in::{CsvIn, Record, Rows, Source, parse_cell, parse_number};
pub use csv_out::RowWriter;
pub use epoch::{EPOCH_SECONDS, epoch_start, epoch_words};
pub use schema::WheelGroup;
pub use shown::number;
pub use suggest::suggest;
pub use table::Table;
