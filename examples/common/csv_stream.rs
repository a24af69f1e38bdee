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

    /// Opens `path`, written by an earlier run with `header`, to continue it after its first
    /// `rows` rows (those a checkpoint saved); later rows, written after that checkpoint, are
    /// dropped, so that the file continues exactly where the resumed run does.
    pub fn resume(path: &Path, header: &str, rows: u64) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut lines = text.lines();
        if lines.next() != Some(header) {
            return Err(format!("{}: not the header '{header}'", path.display()));
        }
        let kept: Vec<&str> = lines.take(rows as usize).collect();
        if kept.len() as u64 != rows {
            return Err(format!(
                "{}: {} rows, the checkpoint counts {rows}",
                path.display(),
                kept.len()
            ));
        }
        crate::common::write_csv(path, header, kept.into_iter().map(str::to_string))?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
        Ok(Self {
            file: std::io::LineWriter::new(file),
            path: path.to_path_buf(),
        })
    }

    /// Appends one line (`row` without its newline).
    pub fn row(&mut self, row: &str) -> Result<(), String> {
        writeln!(self.file, "{row}")
            .map_err(|e| format!("cannot write {}: {e}", self.path.display()))
    }
}
