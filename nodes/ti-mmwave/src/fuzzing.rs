//! Entry point of the cargo-fuzz target in `fuzz/`, also run by a unit test over the
//! regression corpus (`fuzz/corpus/tlv_stream/`), so CI exercises it without cargo-fuzz.
//!
//! It panics only if the decoder breaks a promise: panicking itself, a non-finite point,
//! a byte not accounted for, a buffer beyond its bound, or frames that depend on how the
//! stream was split into reads.

use crate::tlv::{Decoder, DecoderOptions, Frame, Layout, MAGIC, Stats};

/// Small, so that the fuzzer reaches it.
const FUZZ_MAX_FRAME: usize = 2048;

/// Decodes `stream` pushed in chunks of the given sizes (cycled; empty = one chunk).
fn run(stream: &[u8], chunks: &[usize], layout: Layout) -> (Vec<Frame>, Stats) {
    let opts = DecoderOptions { layout, max_frame_bytes: FUZZ_MAX_FRAME, doppler_resolution: Some(0.1) };
    let mut d = Decoder::new(opts);
    let mut frames = Vec::new();
    let mut rest = stream;
    let mut sizes = chunks.iter().cycle();
    while !rest.is_empty() {
        let n = sizes.next().copied().unwrap_or(rest.len()).clamp(1, rest.len());
        d.push(&rest[..n]);
        rest = &rest[n..];
        frames.extend(std::iter::from_fn(|| d.next_frame()));
        // At most one frame, and the start of a magic word it may end in.
        assert!(d.pending() < FUZZ_MAX_FRAME + MAGIC.len(), "buffer grew to {}", d.pending());
    }
    d.finish();
    frames.extend(std::iter::from_fn(|| d.next_frame()));
    assert_eq!(d.pending(), 0, "bytes left after the end");
    let stats = d.stats().clone();
    assert_eq!(stats.accounted(), stats.bytes, "bytes not accounted for: {stats:?}");
    assert_eq!(stats.frames as usize, frames.len());
    for f in &frames {
        assert!(f.points.iter().all(|p| [p.x, p.y, p.z, p.v, p.power].iter().all(|v| v.is_finite())));
        assert!(f.total_len <= FUZZ_MAX_FRAME);
    }
    (frames, stats)
}

/// `data[0] % 8` leading bytes give chunk sizes (1–256); the rest is the stream. Each
/// layout decodes it whole, byte by byte and in those chunks, with the same result.
pub fn tlv_stream(data: &[u8]) {
    let Some((&k, rest)) = data.split_first() else { return };
    let k = usize::from(k % 8).min(rest.len());
    let chunks: Vec<usize> = rest[..k].iter().map(|&b| usize::from(b) + 1).collect();
    let stream = &rest[k..];
    for layout in [Layout::Auto, Layout::Sdk3, Layout::Iwr1443] {
        let whole = run(stream, &[], layout);
        assert_eq!(run(stream, &chunks, layout), whole, "chunks {chunks:?} changed the result");
        if stream.len() <= 8192 {
            assert_eq!(run(stream, &[1], layout), whole, "byte by byte changed the result");
        }
    }
}
