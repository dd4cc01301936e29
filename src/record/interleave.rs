//! Merges per-channel message streams into one stream in log-time order,
//! as viewers and `doctor` want the data section.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// One encoded message and its log time in ns.
pub(crate) struct Timed {
    pub log_time_ns: u64,
    pub data: Vec<u8>,
}

/// A channel's messages, in non-decreasing log time.
pub(crate) type Messages<'a> = Box<dyn Iterator<Item = Timed> + 'a>;

/// Yields `(stream index, message)` over all streams by log time; equal
/// times go in stream order, so the output is deterministic.
pub(crate) fn merge(mut streams: Vec<Messages<'_>>) -> impl Iterator<Item = (usize, Timed)> + '_ {
    let mut heads: Vec<Option<Timed>> = streams.iter_mut().map(Iterator::next).collect();
    let mut queue: BinaryHeap<Reverse<(u64, usize)>> = heads
        .iter()
        .enumerate()
        .filter_map(|(i, head)| head.as_ref().map(|m| Reverse((m.log_time_ns, i))))
        .collect();
    std::iter::from_fn(move || {
        let Reverse((_, i)) = queue.pop()?;
        let next = streams[i].next();
        if let Some(m) = &next {
            queue.push(Reverse((m.log_time_ns, i)));
        }
        let message = std::mem::replace(&mut heads[i], next)?;
        Some((i, message))
    })
}
