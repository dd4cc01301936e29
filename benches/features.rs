//! Feature-extraction throughput: `extract` on recordings of 4 channels ×
//! 2 s at 25.6 kHz (rub-like, κ = 1.6 context with tach), one thread and
//! rayon over 2 threads. Run: `cargo bench --bench features`.

use std::time::Instant;

use rayon::prelude::*;
use rubsim::features::synthetic::rub_like;
use rubsim::features::{Context, extract};

const FS: f64 = 25_600.0;
const CHANNELS: usize = 4;
const REPETITIONS: usize = 21;
/// Recordings per repetition in the parallel run, enough to keep 2 workers busy.
const BATCH: usize = 16;

struct Recording {
    channels: Vec<Vec<f64>>,
    ctx: Context,
}

fn recording(seed: u64) -> Recording {
    let records: Vec<_> = (0..CHANNELS as u64)
        .map(|c| rub_like(2.0, FS, 40.0, 64.0, 6, seed * 10 + c))
        .collect();
    let ctx = Context {
        blade_count: Some(6),
        inner_spool_hz: Some(40.0),
        outer_spool_hz: Some(64.0),
        inner_tach_s: Some(records[0].inner_tach_s.clone()),
        outer_tach_s: Some(records[0].outer_tach_s.clone()),
        ..Context::default()
    };
    Recording {
        channels: records.into_iter().map(|r| r.signal).collect(),
        ctx,
    }
}

/// Features of every channel; the count keeps the work from being optimised away.
fn extract_recording(r: &Recording) -> usize {
    r.channels
        .iter()
        .map(|x| extract(x, FS, &r.ctx).expect("valid recording").len())
        .sum()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let batch: Vec<Recording> = (0..BATCH as u64).map(recording).collect();
    println!("features per recording: {}", extract_recording(&batch[0]));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        let per_recording = pool.install(|| {
            // Warm-up: FFT plans are made once per thread and length.
            batch.par_iter().for_each(|r| {
                extract_recording(r);
            });
            let times: Vec<f64> = (0..REPETITIONS)
                .map(|_| {
                    let start = Instant::now();
                    let n: usize = batch.par_iter().map(extract_recording).sum();
                    assert!(n > 0);
                    start.elapsed().as_secs_f64() / BATCH as f64
                })
                .collect();
            median(times)
        });
        println!(
            "{threads} thread(s): median {:.2} ms per recording ({CHANNELS} ch × 2 s @ 25.6 kHz), {:.1} recordings/s (median of {REPETITIONS} batches of {BATCH})",
            per_recording * 1e3,
            1.0 / per_recording
        );
    }
}
