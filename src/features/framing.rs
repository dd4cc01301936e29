//! Frames (segments) of a record: fixed length, fixed hop, the last partial
//! frame dropped. Used for per-window features and Welch segments.

use super::error::{FeatureError, Result, check_count};

/// Frame length and hop, in samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Framing {
    pub frame_len: usize,
    pub hop: usize,
}

impl Framing {
    /// Frames of `frame_len` ≥ 8 samples every `hop` ≥ 1 samples.
    pub fn new(frame_len: usize, hop: usize) -> Result<Self> {
        check_count("frame_len", frame_len, 8)?;
        check_count("hop", hop, 1)?;
        Ok(Self { frame_len, hop })
    }

    /// Number of whole frames in `len` samples (0 if shorter than a frame).
    pub fn count(&self, len: usize) -> usize {
        if len < self.frame_len {
            0
        } else {
            1 + (len - self.frame_len) / self.hop
        }
    }

    /// The frames of `signal`; an error if it holds no whole frame.
    pub fn frames<'a>(
        &self,
        signal: &'a [f64],
    ) -> Result<impl Iterator<Item = &'a [f64]> + use<'a>> {
        // Fields are public: re-check a hand-built value.
        Self::new(self.frame_len, self.hop)?;
        if signal.len() < self.frame_len {
            return Err(FeatureError::TooShort {
                name: "signal (for one frame)",
                len: signal.len(),
                min: self.frame_len,
            });
        }
        Ok(signal.windows(self.frame_len).step_by(self.hop))
    }
}
