//! What can go wrong reading a model.

use thiserror::Error;

/// A model file that cannot be read, each naming the file.
#[derive(Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The file (or one it refers to) could not be read.
    #[error("{path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// Not valid glTF: bad JSON, a bad GLB header, a reference to
    /// something that does not exist.
    #[error("{path}: not valid glTF: {reason}")]
    Format {
        /// The file.
        path: String,
        /// What the parser said.
        reason: String,
    },
    /// Valid glTF whose data is wrong: an accessor past the end of its
    /// buffer, an index out of range, NaN positions, a node cycle.
    #[error("{path}: {what}")]
    Data {
        /// The file.
        path: String,
        /// Which part, and what is wrong with it.
        what: String,
    },
    /// An image that cannot be decoded, or is too large.
    #[error("{path}: image {index}: {reason}")]
    Image {
        /// The file.
        path: String,
        /// The image's index.
        index: usize,
        /// Why.
        reason: String,
    },
}

impl ModelError {
    pub(crate) fn data(path: &str, what: impl Into<String>) -> ModelError {
        ModelError::Data {
            path: path.to_owned(),
            what: what.into(),
        }
    }
}

// Debug is the message, so `main() -> Result<(), ModelError>` prints a
// readable line.
impl std::fmt::Debug for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}
