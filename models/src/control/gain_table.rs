//! Per-recruitment-level gain tables (sec 2.5.3, Fig 2.13(b)): the controller's gains
//! are looked up by the recruitment level the state machine outputs (a form of gain
//! scheduling for the bundle's hybrid nature). A table with one entry serves every
//! level (the SEM, or a controller tuned once).

use serde::{Deserialize, Serialize};

use crate::error::{ModelError, Result};

/// Gains indexed by recruitment level (entry 0 for RL1); levels beyond the table use
/// its last entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct GainTable<T> {
    /// One entry per level, RL1 first.
    pub levels: Vec<T>,
}

impl<T: Clone> GainTable<T> {
    /// A table with the same gains for every level.
    pub fn uniform(gains: T) -> Self {
        Self {
            levels: vec![gains],
        }
    }

    /// A table from per-level gains, RL1 first.
    pub fn per_level(levels: Vec<T>) -> Self {
        Self { levels }
    }

    /// Gains for gain index `index` (0 for RL1 or the SEM).
    pub fn lookup(&self, index: usize) -> &T {
        &self.levels[index.min(self.levels.len() - 1)]
    }

    /// Checks that the table is not empty; `name` names it in the error.
    pub fn validate_len(&self, name: &str) -> Result<()> {
        if self.levels.is_empty() {
            Err(ModelError::WrongLength {
                name: name.to_string(),
                expected: 1,
                got: 0,
            })
        } else {
            Ok(())
        }
    }
}
