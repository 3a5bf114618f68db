//! The seal a finished shard writes into its manifest: how many rows its
//! CSV holds and the FNV-1a hash of the CSV's bytes ([`crate::checksum`]).
//! A merge reads the CSV back and refuses it unless both still match, so a
//! file cut short by a killed job, copied over from another shard or
//! edited by hand is refused by name instead of merged. The manifest is
//! written after the CSV, so a shard without one never finished.

use serde::{Deserialize, Serialize};

use super::Shard;
use crate::checksum::fnv1a64_hex;

/// The rows a shard wrote: `"rows": {"count": …, "fnv1a64": "…"}` in its
/// manifest.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Seal {
    /// Rows in the CSV (not counting its header).
    pub count: usize,
    /// FNV-1a 64 of the whole CSV file, header included, as 16 hex digits.
    pub fnv1a64: String,
}

impl Seal {
    /// The seal of `csv`, a file of `count` rows.
    pub fn of(csv: &str, count: usize) -> Self {
        Self {
            count,
            fnv1a64: fnv1a64_hex(csv.as_bytes()),
        }
    }

    /// Refuses `csv` (read back with `count` rows) unless it is the file
    /// this seal was made of; `rerun` says which shard to run again.
    pub fn check(&self, csv: &str, count: usize, rerun: &str) -> Result<(), String> {
        if count != self.count {
            return Err(format!(
                "holds {count} rows, but its manifest says the shard wrote {} (a job killed while writing, or a file changed since); {rerun}",
                self.count
            ));
        }
        let found = fnv1a64_hex(csv.as_bytes());
        if found != self.fnv1a64 {
            return Err(format!(
                "its rows are not the ones the shard wrote (FNV-1a {found}, the manifest says {}): the file was changed or replaced since; {rerun}",
                self.fnv1a64
            ));
        }
        Ok(())
    }
}

/// Why a manifest without a seal is refused: a shard written by a vermis
/// that did not seal its rows cannot be checked.
pub fn unsealed(rerun: &str) -> String {
    format!(
        "has no `rows` seal (it was written by an older vermis, which did not record its rows' count and checksum), so its rows cannot be checked; {rerun} with this vermis"
    )
}

/// What to do about a refused shard: run it (or, unsharded, the whole
/// `what`, "sweep" or "optimisation") again.
pub fn rerun(shard: Shard, what: &str) -> String {
    match shard.count {
        1 => format!("run the {what} again"),
        n => format!("run shard {}/{n} of the {what} again", shard.index),
    }
}
