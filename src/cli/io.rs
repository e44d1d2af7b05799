//! What every one-shot command shares: read a document, print the answer or
//! the problem document the endpoint would have sent.

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::api::ApiError;
use crate::app::ServiceError;

/// Pretty JSON of an answer.
pub(crate) fn to_json<T: serde::Serialize>(v: &T) -> Result<String, ServiceError> {
    serde_json::to_string_pretty(v).map_err(|e| ServiceError::Internal(e.to_string()))
}

/// Writes an output file.
pub(crate) fn write(path: &Path, text: &str) -> Result<(), ServiceError> {
    std::fs::write(path, text)
        .map_err(|e| ServiceError::Internal(format!("{}: {e}", path.display())))
}

/// Reads FILE (`-`: stdin), prints the answer on stdout (exit 0) or the
/// problem document on stderr (exit 2), as the endpoint would have.
pub(crate) fn one_shot(
    file: &PathBuf,
    f: impl FnOnce(&[u8]) -> Result<String, ServiceError>,
) -> anyhow::Result<i32> {
    let mut body = Vec::new();
    if file.as_os_str() == "-" {
        std::io::stdin().read_to_end(&mut body)?;
    } else {
        body = std::fs::read(file).map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    }
    match f(&body) {
        Ok(out) => {
            println!("{out}");
            Ok(0)
        }
        Err(e) => {
            let problem = ApiError::from(e).problem();
            eprintln!("{}", serde_json::to_string_pretty(&problem)?);
            Ok(2)
        }
    }
}
