//! Simulation against theory: per-step comparison statistics, trajectory
//! samples, and the `report.json` / `trajectory.csv` writers of the
//! contracts in docs/src/cli.md. No Bevy: the plugin feeds it, tests read it directly.
//!
//! - [`track`]: the per-worm accumulators updated every step (mean speed over
//!   whole periods, back-slip, tracking error, resting set, spike forces).
//! - [`feedback`]: a λ-tracking loop's history and its judgement.
//! - [`recorder`]: samples every `output.sample_every` for the CSV.
//! - [`steady`]: the steady mean speed over the last whole periods.
//! - [`summary`]: the report types (serde) built from the tracks.
//! - [`mod@write`]: the files.

pub mod feedback;
pub mod plot;
pub mod prediction;
pub mod recorder;
pub mod steady;
pub mod summary;
pub mod track;
pub mod write;

pub use recorder::Recorder;
pub use summary::{Report, WormReport};
pub use track::WormTrack;
