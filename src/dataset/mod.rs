//! Datasets: scenario files with drawn parameters, one draw per recording
//! index, and the labelled recording of each draw.

pub mod confusers;
pub mod draw;
pub mod engine;
pub mod generate;
pub mod info;
pub mod lock;
pub mod manifest;
pub mod merge;
pub mod outdir;
pub mod param;
mod preflight;
pub mod recorder;
pub mod scenario;
pub mod seeds;
pub mod sensor_draw;
pub mod severity;
pub mod split;
mod truncated_normal;

pub use draw::{Class, Draw, draw, draw_attempt};
pub use recorder::{Layout, record, record_to};
pub use scenario::DatasetScenario;
pub use severity::Severity;
