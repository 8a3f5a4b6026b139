//! Every file and every JSON document the CLI writes goes through these helpers (figures
//! through [`crate::plots`]), so that how a file is written is decided in one place. Files are
//! written to a temporary file in the same folder and renamed (no half-written output).

use anyhow::{Context, Result};
use serde::Serialize;
use std::path::Path;

/// Create `dir` and its parents.
pub fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))
}

/// Write `text` to `path` through a temporary file in the same folder.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    write_bytes(path, text.as_bytes())
}

/// Write `bytes` to `path` through a temporary file in the same folder.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp-write");
    let tmp = path.with_file_name(name);
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display()))
}

/// A record as pretty-printed JSON with a final newline.
pub fn json_text<T: Serialize>(value: &T) -> Result<String> {
    Ok(serde_json::to_string_pretty(value)? + "\n")
}

/// Write a record to `path` as pretty-printed JSON.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    write_text(path, &json_text(value)?)
}

/// Print a record on stdout as pretty-printed JSON.
pub fn print_json<T: Serialize>(value: &T) -> Result<()> {
    print!("{}", json_text(value)?);
    Ok(())
}

/// CSV text: the header, then the rows.
pub fn csv_text<R: AsRef<[String]>>(header: &[&str], rows: &[R]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.write_record(r.as_ref())?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("formatting CSV: {e}"))?;
    Ok(String::from_utf8(bytes)?)
}

/// Write a CSV file: the header, then the rows.
pub fn write_csv<R: AsRef<[String]>>(path: &Path, header: &[&str], rows: &[R]) -> Result<()> {
    write_text(path, &csv_text(header, rows)?)
}

/// A number in CSV files: 9 significant digits, exponent form.
pub fn num(v: f64) -> String {
    format!("{v:.8e}")
}

/// An optional number in CSV files: empty if absent.
pub fn num_opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_default()
}
