//! Reading a run folder's `timeseries.csv` back (the plots and the report use it).

use crate::error::{Result, TestbedError};
use std::path::{Path, PathBuf};

/// A run's time series: named columns of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeSeries {
    /// The file it came from.
    pub path: PathBuf,
    /// Column names, in file order (`time_s`, `angle_deg`, ...).
    pub names: Vec<String>,
    /// Columns, in the same order.
    pub columns: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// Reads `path` (a header line, then comma-separated numbers).
    ///
    /// Errors name the file and the line of a malformed row.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| TestbedError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses CSV text (`path` only names the source in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let bad = |line: usize, message: String| TestbedError::TimeSeries {
            path: path.to_path_buf(),
            message: format!("line {line}: {message}"),
        };
        let mut lines = text.lines();
        let header = lines
            .next()
            .filter(|h| !h.trim().is_empty())
            .ok_or_else(|| bad(1, "no header line".into()))?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        let mut columns = vec![Vec::new(); names.len()];
        for (i, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != names.len() {
                return Err(bad(
                    i + 2,
                    format!("{} fields, the header has {}", fields.len(), names.len()),
                ));
            }
            for (k, f) in fields.iter().enumerate() {
                let v: f64 = f.trim().parse().map_err(|_| {
                    bad(
                        i + 2,
                        format!("column '{}': '{}' is not a number", names[k], f),
                    )
                })?;
                columns[k].push(v);
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            names,
            columns,
        })
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// The column `name`, or an error naming it and the file.
    pub fn require(&self, name: &str) -> Result<&[f64]> {
        self.column(name).ok_or_else(|| TestbedError::TimeSeries {
            path: self.path.clone(),
            message: format!("no column '{name}'"),
        })
    }

    /// `(x, y)` pairs of two columns, `y` scaled by `scale` (e.g. Pa -> kPa).
    pub fn pairs(&self, x: &str, y: &str, scale: f64) -> Option<Vec<(f64, f64)>> {
        let (x, y) = (self.column(x)?, self.column(y)?);
        Some(x.iter().zip(y).map(|(a, b)| (*a, b * scale)).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_columns_and_names_a_malformed_line() {
        let p = Path::new("runs/x/timeseries.csv");
        let ts = TimeSeries::parse("time_s,angle_deg\n0.01,-25\n0.02,-24.5\n", p).unwrap();
        assert_eq!(ts.len(), 2);
        assert_eq!(ts.column("angle_deg"), Some(&[-25.0, -24.5][..]));
        assert!(ts.column("nope").is_none());
        let e = ts.require("nope").unwrap_err().to_string();
        assert!(e.contains("timeseries.csv") && e.contains("nope"), "{e}");
        let e = TimeSeries::parse("a,b\n1,2\n3\n", p)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3"), "{e}");
        // regression (issue 12, item 8): a malformed time series was reported as a
        // "muscle sidecar"
        assert!(
            e.starts_with("time series ") && !e.contains("sidecar"),
            "{e}"
        );
        let e = TimeSeries::parse("a,b\n1,x\n", p).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("'b'"), "{e}");
        assert!(TimeSeries::parse("", p).is_err());
    }
}
