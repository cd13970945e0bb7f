//! The Fx hash of the keys of the engine's graphs and memos (nodes, node ids and
//! monomials): a few cycles per key, for maps looked up millions of times per
//! derivation.

use std::hash::{BuildHasherDefault, Hasher};

/// A hash map under [`FxHasher`].
pub(super) type HashMap<K, V> = std::collections::HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// The Fx hash (rustc's own): per 8 bytes, h = (rotl(h, 5) ⊕ x) · 0x517cc1b727220a95.
/// Not resistant to chosen collisions, which do not matter here: the keys come from
/// the user's own robot.
#[derive(Default, Clone, Copy)]
pub(super) struct FxHasher(u64);

impl FxHasher {
    #[inline]
    fn add(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for chunk in &mut chunks {
            self.add(u64::from_le_bytes(chunk.try_into().expect("8 bytes")));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut last = [0u8; 8];
            last[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(last));
        }
    }
    #[inline]
    fn write_u8(&mut self, x: u8) {
        self.add(x.into());
    }
    #[inline]
    fn write_u16(&mut self, x: u16) {
        self.add(x.into());
    }
    #[inline]
    fn write_u32(&mut self, x: u32) {
        self.add(x.into());
    }
    #[inline]
    fn write_u64(&mut self, x: u64) {
        self.add(x);
    }
    #[inline]
    fn write_usize(&mut self, x: usize) {
        self.add(x as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        self.0
    }
}
