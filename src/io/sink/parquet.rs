//! Many runs' time histories as one Parquet file (the `parquet` cargo feature): the columns of
//! the CSV record (every one `f64`, in the CSV's units), after two that say whose row it is:
//! `run` (the run's index k in its plan, `u32`) and `name` (text). One record batch per run,
//! in run order, Snappy-compressed. pandas (`read_parquet`), polars and DuckDB read it as it is.

use super::record::History;
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt32Array};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use std::io::Write;
use std::sync::Arc;

/// What went wrong writing the histories.
#[derive(Debug, thiserror::Error)]
pub enum HistoriesError {
    /// Parquet's or Arrow's error (I/O included).
    #[error("{0}")]
    Parquet(#[from] parquet::errors::ParquetError),
    /// Arrow's.
    #[error("{0}")]
    Arrow(#[from] arrow_schema::ArrowError),
    /// A run whose history has other columns than the file's.
    #[error("run {index}: its history has other columns than the file's")]
    Columns {
        /// The run.
        index: usize,
    },
}

/// A Parquet file of histories, written run by run.
pub struct HistoriesWriter<W: Write + Send> {
    writer: ArrowWriter<W>,
    schema: Arc<Schema>,
    names: Vec<String>,
}

impl<W: Write + Send> HistoriesWriter<W> {
    /// A file whose runs have the columns `names` (a [`History`]'s).
    pub fn new(out: W, names: &[String]) -> Result<Self, HistoriesError> {
        let mut fields = vec![Field::new("run", DataType::UInt32, false), Field::new("name", DataType::Utf8, false)];
        fields.extend(names.iter().map(|n| Field::new(n, DataType::Float64, false)));
        let schema = Arc::new(Schema::new(fields));
        let props = WriterProperties::builder().set_compression(Compression::SNAPPY).build();
        let writer = ArrowWriter::try_new(out, schema.clone(), Some(props))?;
        Ok(HistoriesWriter { writer, schema, names: names.to_vec() })
    }

    /// Appends run `index`'s history (nothing for an empty one).
    pub fn write(&mut self, index: usize, name: &str, h: &History) -> Result<(), HistoriesError> {
        if h.rows() == 0 {
            return Ok(());
        }
        if h.names != self.names {
            return Err(HistoriesError::Columns { index });
        }
        let n = h.rows();
        let run = u32::try_from(index).unwrap_or(u32::MAX);
        let mut cols: Vec<ArrayRef> =
            vec![Arc::new(UInt32Array::from(vec![run; n])), Arc::new(StringArray::from(vec![name; n]))];
        cols.extend(h.columns.iter().map(|c| Arc::new(Float64Array::from(c.clone())) as ArrayRef));
        let batch = RecordBatch::try_new(self.schema.clone(), cols)?;
        self.writer.write(&batch)?;
        Ok(())
    }

    /// Writes the footer and returns the writer.
    pub fn finish(self) -> Result<W, HistoriesError> {
        Ok(self.writer.into_inner()?)
    }
}
