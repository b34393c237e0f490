//! Tables of columns (sweep results, exported time series) written as CSV or Parquet.
//!
//! A [`Table`] is named columns of one length: floats (NaN allowed), optional floats
//! (`None` is an empty CSV field and a Parquet null), unsigned integers and strings.
//! CSV has a header line, fields quoted only where they hold `,`, `"` or a line break,
//! and floats written so that they read back to the same `f64` (`0.5`, `1e-7`, `NaN`,
//! `inf`). Parquet is one row group, zstd pages, the columns `DOUBLE`, optional
//! `DOUBLE`, `INT64` (unsigned 64-bit) and `BYTE_ARRAY` (UTF-8 strings).

use std::io::Write;
use std::path::Path;
use std::sync::Arc;

use parquet::basic::{Compression, LogicalType, Repetition, Type as Physical, ZstdLevel};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

/// One column's values.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// Floats.
    F64(Vec<f64>),
    /// Floats that may be missing (a metric that never settled).
    OptF64(Vec<Option<f64>>),
    /// Unsigned integers (indices, seeds, counts).
    U64(Vec<u64>),
    /// Strings.
    Str(Vec<String>),
}

impl Column {
    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Self::F64(v) => v.len(),
            Self::OptF64(v) => v.len(),
            Self::U64(v) => v.len(),
            Self::Str(v) => v.len(),
        }
    }

    /// Whether it has no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i` as CSV field text (empty if missing or out of range).
    fn csv_field(&self, i: usize) -> String {
        match self {
            Self::F64(v) => v.get(i).map_or_else(String::new, |x| float_text(*x)),
            Self::OptF64(v) => v
                .get(i)
                .copied()
                .flatten()
                .map_or_else(String::new, float_text),
            Self::U64(v) => v.get(i).map_or_else(String::new, u64::to_string),
            Self::Str(v) => v.get(i).map_or_else(String::new, |s| quoted(s)),
        }
    }
}

/// A float as text that reads back to the same `f64`.
fn float_text(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        format!("{x:?}")
    }
}

/// A CSV field, quoted where needed.
fn quoted(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// Why a table cannot be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// Columns of different lengths, or names and columns that do not pair up.
    #[error("column `{name}` has {got} rows, the table {expected}")]
    Shape {
        /// The column.
        name: String,
        /// Its length.
        got: usize,
        /// The table's.
        expected: usize,
    },
    /// Writing failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The Parquet writer failed.
    #[error("{path}: {message}")]
    Parquet {
        /// The file.
        path: String,
        /// The writer's message.
        message: String,
    },
}

/// Named columns of one length.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names, in order.
    pub names: Vec<String>,
    /// Columns, as named.
    pub columns: Vec<Column>,
}

impl Table {
    /// Appends a column.
    pub fn push(&mut self, name: impl Into<String>, column: Column) {
        self.names.push(name.into());
        self.columns.push(column);
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&Column> {
        let i = self.names.iter().position(|n| n == name)?;
        self.columns.get(i)
    }

    /// Number of rows (of the first column; 0 without columns).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    /// Every column as long as the first.
    ///
    /// # Errors
    /// [`TableError::Shape`] naming the first column that is not.
    pub fn check(&self) -> Result<(), TableError> {
        let rows = self.rows();
        for (name, c) in self.names.iter().zip(&self.columns) {
            if c.len() != rows {
                return Err(TableError::Shape {
                    name: name.clone(),
                    got: c.len(),
                    expected: rows,
                });
            }
        }
        if self.names.len() != self.columns.len() {
            return Err(TableError::Shape {
                name: "(names)".to_owned(),
                got: self.names.len(),
                expected: self.columns.len(),
            });
        }
        Ok(())
    }

    /// The table as CSV text: a header line, then one line per row.
    ///
    /// # Errors
    /// [`TableError::Shape`] if the columns differ in length.
    pub fn to_csv(&self) -> Result<String, TableError> {
        self.check()?;
        let mut out = self
            .names
            .iter()
            .map(|n| quoted(n))
            .collect::<Vec<_>>()
            .join(",");
        out.push('\n');
        for i in 0..self.rows() {
            let line: Vec<String> = self.columns.iter().map(|c| c.csv_field(i)).collect();
            out.push_str(&line.join(","));
            out.push('\n');
        }
        Ok(out)
    }

    /// Writes the table as CSV to `path`.
    ///
    /// # Errors
    /// [`TableError::Shape`], or [`TableError::Io`] naming the file.
    pub fn write_csv(&self, path: &Path) -> Result<(), TableError> {
        let text = self.to_csv()?;
        std::fs::write(path, text).map_err(|source| TableError::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// Writes the table as Parquet to `path`.
    ///
    /// # Errors
    /// [`TableError::Shape`], [`TableError::Io`] or [`TableError::Parquet`] naming the
    /// file.
    pub fn write_parquet(&self, path: &Path) -> Result<(), TableError> {
        self.check()?;
        let name = path.display().to_string();
        let file = std::fs::File::create(path).map_err(|source| TableError::Io {
            path: name.clone(),
            source,
        })?;
        let mut w = std::io::BufWriter::new(file);
        self.parquet_into(&mut w).map_err(|e| TableError::Parquet {
            path: name.clone(),
            message: e.to_string(),
        })?;
        w.flush()
            .map_err(|source| TableError::Io { path: name, source })
    }

    /// The Parquet file into `w`.
    fn parquet_into<W: Write + Send>(&self, w: W) -> parquet::errors::Result<()> {
        let mut fields = Vec::new();
        for (name, c) in self.names.iter().zip(&self.columns) {
            let (physical, repetition, logical) = match c {
                Column::F64(_) => (Physical::DOUBLE, Repetition::REQUIRED, None),
                Column::OptF64(_) => (Physical::DOUBLE, Repetition::OPTIONAL, None),
                Column::U64(_) => (
                    Physical::INT64,
                    Repetition::REQUIRED,
                    Some(LogicalType::integer(64, false)),
                ),
                Column::Str(_) => (
                    Physical::BYTE_ARRAY,
                    Repetition::REQUIRED,
                    Some(LogicalType::String),
                ),
            };
            fields.push(Arc::new(
                Type::primitive_type_builder(name, physical)
                    .with_repetition(repetition)
                    .with_logical_type(logical)
                    .build()?,
            ));
        }
        let schema = Type::group_type_builder("table")
            .with_fields(fields)
            .build()?;
        let props = WriterProperties::builder()
            .set_compression(Compression::ZSTD(ZstdLevel::default()))
            .build();
        let mut writer = SerializedFileWriter::new(w, Arc::new(schema), Arc::new(props))?;
        let mut group = writer.next_row_group()?;
        for c in &self.columns {
            let Some(mut cw) = group.next_column()? else {
                return Err(parquet::errors::ParquetError::General(
                    "fewer columns in the schema than in the table".to_owned(),
                ));
            };
            match c {
                Column::F64(v) => {
                    cw.typed::<DoubleType>().write_batch(v, None, None)?;
                }
                Column::OptF64(v) => {
                    let levels: Vec<i16> = v.iter().map(|x| i16::from(x.is_some())).collect();
                    let present: Vec<f64> = v.iter().filter_map(|x| *x).collect();
                    cw.typed::<DoubleType>()
                        .write_batch(&present, Some(&levels), None)?;
                }
                Column::U64(v) => {
                    // Unsigned 64-bit integers travel as the bits of INT64.
                    let bits: Vec<i64> = v
                        .iter()
                        .map(|x| i64::from_ne_bytes(x.to_ne_bytes()))
                        .collect();
                    cw.typed::<Int64Type>().write_batch(&bits, None, None)?;
                }
                Column::Str(v) => {
                    let bytes: Vec<ByteArray> =
                        v.iter().map(|s| ByteArray::from(s.as_str())).collect();
                    cw.typed::<ByteArrayType>()
                        .write_batch(&bytes, None, None)?;
                }
            }
            cw.close()?;
        }
        group.close()?;
        writer.close()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_only_where_needed_and_floats_round_trip() {
        let mut t = Table::default();
        t.push("x", Column::F64(vec![0.5, 1e-7, f64::NAN]));
        t.push("t", Column::OptF64(vec![Some(1.0), None, Some(0.1 + 0.2)]));
        t.push(
            "s",
            Column::Str(vec!["a".into(), "b,c".into(), "d\"e".into()]),
        );
        let csv = t.to_csv().unwrap();
        assert_eq!(
            csv,
            "x,t,s\n0.5,1.0,a\n1e-7,,\"b,c\"\nNaN,0.30000000000000004,\"d\"\"e\"\n"
        );
        assert_eq!(
            "0.30000000000000004".parse::<f64>().unwrap().to_bits(),
            (0.1_f64 + 0.2).to_bits()
        );
    }

    #[test]
    fn a_ragged_table_is_refused() {
        let mut t = Table::default();
        t.push("a", Column::U64(vec![1, 2]));
        t.push("b", Column::U64(vec![1]));
        assert!(matches!(t.check(), Err(TableError::Shape { ref name, .. }) if name == "b"));
    }

    #[test]
    fn parquet_starts_and_ends_with_its_magic() {
        let mut t = Table::default();
        t.push("a", Column::U64(vec![1, u64::MAX]));
        t.push("b", Column::OptF64(vec![None, Some(2.0)]));
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.parquet");
        t.write_parquet(&p).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        assert_eq!(&bytes[..4], b"PAR1");
        assert_eq!(&bytes[bytes.len() - 4..], b"PAR1");
    }
}
