//! A CSV file written row by row while a long run goes, for the examples whose runs take
//! hours: a run stopped part-way (killed, out of time, a step error) leaves every row it
//! had reached.

use std::io::Write;
use std::path::{Path, PathBuf};

/// A CSV file open for appending rows, each written through to the file as it comes.
pub struct CsvStream {
    file: std::io::LineWriter<std::fs::File>,
    path: PathBuf,
}

impl CsvStream {
    /// Creates (or truncates) `path` and writes `header` as its first line.
    pub fn create(path: &Path, header: &str) -> Result<Self, String> {
        let file = std::fs::File::create(path)
            .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        let mut stream = Self {
            file: std::io::LineWriter::new(file),
            path: path.to_path_buf(),
        };
        stream.row(header)?;
        Ok(stream)
    }

    /// Appends one line (`row` without its newline).
    pub fn row(&mut self, row: &str) -> Result<(), String> {
        writeln!(self.file, "{row}")
            .map_err(|e| format!("cannot write {}: {e}", self.path.display()))
    }
}
