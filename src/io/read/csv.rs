//! The one CSV reader: a header row naming the columns, then rows of cells. Cells are trimmed,
//! lines starting with `#` are comments, every row has as many cells as the header, and every
//! error names its line (the header is line 1) and, for a cell, its column.
//!
//! Package tables, thrust tables, manoeuvre replays, recorded joystick axes, flight logs and run
//! records are all read through it.

use std::fmt;

/// Where and why a CSV text could not be read.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvError {
    /// 1-based line, when known.
    pub line: Option<u64>,
    /// The column, for a cell.
    pub column: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for CsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, &self.column) {
            (Some(l), Some(c)) => write!(f, "line {l}, column `{c}`: {}", self.message),
            (Some(l), None) => write!(f, "line {l}: {}", self.message),
            (None, Some(c)) => write!(f, "column `{c}`: {}", self.message),
            (None, None) => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for CsvError {}

/// A CSV text: its header and rows, cells still text.
#[derive(Debug, Clone, PartialEq)]
pub struct Csv {
    headers: Vec<String>,
    rows: Vec<(u64, Vec<String>)>,
}

impl Csv {
    /// Parses `text`: the header and every row (same number of cells each).
    pub fn parse(text: &str) -> Result<Csv, CsvError> {
        let at = |line: Option<u64>, message: String| CsvError { line, column: None, message };
        let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).comment(Some(b'#')).from_reader(text.as_bytes());
        let headers: Vec<String> =
            rdr.headers().map_err(|e| at(Some(1), format!("bad header: {e}")))?.iter().map(String::from).collect();
        if headers.iter().all(String::is_empty) {
            return Err(at(Some(1), "no header row".into()));
        }
        let mut rows = Vec::new();
        for rec in rdr.records() {
            let rec = rec.map_err(|e| {
                let line = e.position().map(|p| p.line());
                let message = match e.kind() {
                    csv::ErrorKind::UnequalLengths { len, .. } => {
                        format!("{len} values, expected {} (one per column of the header)", headers.len())
                    }
                    _ => e.to_string(),
                };
                at(line, message)
            })?;
            let line = rec.position().map_or(0, |p| p.line());
            rows.push((line, rec.iter().map(String::from).collect()));
        }
        Ok(Csv { headers, rows })
    }

    /// Parses a record that x2c wrote row by row, each row ending in a newline. A last line
    /// without its newline is a row torn by a writer killed in mid-write (a SIGKILL can cut a
    /// write to a file short); it is left out, and its line is returned so that the reader can
    /// say so. Every whole row must still be whole.
    pub fn parse_record(text: &str) -> Result<(Csv, Option<u64>), CsvError> {
        if text.is_empty() || text.ends_with('\n') {
            return Ok((Csv::parse(text)?, None));
        }
        let Some(cut) = text.rfind('\n') else {
            return Err(CsvError { line: Some(1), column: None, message: "no whole header line".into() });
        };
        let whole = &text[..=cut];
        let torn = whole.bytes().filter(|&b| b == b'\n').count() as u64 + 1;
        Ok((Csv::parse(whole)?, Some(torn)))
    }

    /// The column names.
    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// How many rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The line of row `row` (0-based).
    pub fn line(&self, row: usize) -> u64 {
        self.rows.get(row).map_or(0, |r| r.0)
    }

    /// The index of column `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// The index of column `name`, or an error naming it; `why` says who needs it.
    pub fn require(&self, name: &str, why: &str) -> Result<usize, CsvError> {
        self.index(name).ok_or_else(|| CsvError {
            line: Some(1),
            column: None,
            message: format!("no column `{name}` ({why}); the header has {}", self.headers.join(", ")),
        })
    }

    /// The finite number in row `row`, column `col`.
    pub fn number(&self, row: usize, col: usize) -> Result<f64, CsvError> {
        let cell = self.rows.get(row).and_then(|r| r.1.get(col)).map_or("", String::as_str);
        cell.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| CsvError {
            line: Some(self.line(row)),
            column: self.headers.get(col).cloned(),
            message: format!("`{cell}` is not a finite number"),
        })
    }

    /// Every row's number in column `col`, NaN and infinities accepted (for readers that report
    /// them with more context themselves).
    pub fn column_any(&self, col: usize) -> Result<Vec<f64>, CsvError> {
        (0..self.len())
            .map(|r| {
                let cell = self.rows.get(r).and_then(|x| x.1.get(col)).map_or("", String::as_str);
                cell.parse::<f64>().map_err(|_| CsvError {
                    line: Some(self.line(r)),
                    column: self.headers.get(col).cloned(),
                    message: format!("`{cell}` is not a number"),
                })
            })
            .collect()
    }

    /// Every row's number in column `col`.
    pub fn column(&self, col: usize) -> Result<Vec<f64>, CsvError> {
        (0..self.len()).map(|r| self.number(r, col)).collect()
    }

    /// Column `col`, which must increase strictly down the rows.
    pub fn increasing(&self, col: usize) -> Result<Vec<f64>, CsvError> {
        let xs = self.column(col)?;
        if let Some(i) = xs.windows(2).position(|w| w[1] <= w[0]) {
            return Err(CsvError {
                line: Some(self.line(i + 1)),
                column: self.headers.get(col).cloned(),
                message: format!("{} does not increase (after {})", xs[i + 1], xs[i]),
            });
        }
        Ok(xs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_numbers_and_names_bad_cells() {
        let c = Csv::parse("# a comment\nt_s, x\n0, 1\n1,2.5\n").unwrap();
        assert_eq!(c.headers(), ["t_s", "x"]);
        assert_eq!(c.column(1).unwrap(), vec![1.0, 2.5]);
        assert_eq!(c.line(1), 4);
        let c = Csv::parse("t_s,x\n0,1\n1,nan\n").unwrap();
        let e = c.column(1).unwrap_err();
        assert_eq!((e.line, e.column.as_deref()), (Some(3), Some("x")));
        assert_eq!(e.to_string(), "line 3, column `x`: `nan` is not a finite number");
        let e = Csv::parse("t_s,x\n0,1\n1\n").unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("1 values, expected 2"), "{e}");
        let c = Csv::parse("t_s\n0\n0\n").unwrap();
        assert_eq!(c.increasing(0).unwrap_err().line, Some(3));
        assert!(c.require("x", "the mapping names it").unwrap_err().to_string().contains("no column `x`"));
    }

    #[test]
    fn a_record_drops_only_its_torn_last_line() {
        let (c, torn) = Csv::parse_record("t_s,x\n0,1\n1,2\n").unwrap();
        assert_eq!((c.len(), torn), (2, None));
        // torn inside the last cell: every cell is there, but the row has no newline
        let (c, torn) = Csv::parse_record("t_s,x\n0,1\n1,2.2").unwrap();
        assert_eq!((c.len(), torn), (1, Some(3)));
        assert_eq!(c.column(1).unwrap(), vec![1.0]);
        let (c, torn) = Csv::parse_record("t_s,x\n0,1\n1,").unwrap();
        assert_eq!((c.len(), torn), (1, Some(3)));
        // a short row that has its newline is an error, not a tear
        assert_eq!(Csv::parse_record("t_s,x\n0\n1,2").unwrap_err().line, Some(2));
        assert_eq!(Csv::parse_record("t_s,x").unwrap_err().message, "no whole header line");
    }
}
