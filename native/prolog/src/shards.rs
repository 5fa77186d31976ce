//! A map from 64-bit keys to values that many threads use at once.
//!
//! The keys are spread over shards, each a hash map under a lock of its
//! own, so threads that use different keys rarely wait for each other and
//! an operation holds one lock. A map, like each shard, is as large as the
//! most entries it held at one time.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::{Mutex, MutexGuard, OnceLock};

/// Shards of a map; a power of two.
const SHARDS: usize = 64;

/// Mixes a key into a hash whose high and low bits both vary: keys such as
/// SWI-Prolog atom handles differ in their middle bits only.
fn mix(key: u64) -> u64 {
    let product = key.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    product ^ (product >> 32)
}

#[derive(Default)]
pub struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &byte in bytes {
            self.0 = mix(self.0 ^ u64::from(byte));
        }
    }

    fn write_u64(&mut self, key: u64) {
        self.0 = mix(key);
    }

    fn write_usize(&mut self, key: usize) {
        self.0 = mix(key as u64);
    }
}

type Shard<V> = Mutex<HashMap<u64, V, BuildHasherDefault<KeyHasher>>>;

pub struct ShardedMap<V> {
    shards: OnceLock<Box<[Shard<V>]>>,
}

impl<V> ShardedMap<V> {
    pub const fn new() -> Self {
        ShardedMap { shards: OnceLock::new() }
    }

    /// The shard of `key`, locked.
    pub fn lock(&self, key: u64) -> MutexGuard<'_, HashMap<u64, V, BuildHasherDefault<KeyHasher>>> {
        let shards = self
            .shards
            .get_or_init(|| (0..SHARDS).map(|_| Mutex::new(HashMap::default())).collect());
        // The top bits pick the shard; the map in it hashes the key again.
        let shard = &shards[(mix(key) >> (64 - SHARDS.trailing_zeros())) as usize];
        // No code panics while it holds a shard's lock.
        shard.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

impl<V> Default for ShardedMap<V> {
    fn default() -> Self {
        ShardedMap::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_are_found_by_their_keys() {
        let map = ShardedMap::new();
        for key in 0..1000u64 {
            map.lock(key << 7 | 5).insert(key << 7 | 5, key);
        }
        for key in 0..1000u64 {
            assert_eq!(map.lock(key << 7 | 5).get(&(key << 7 | 5)), Some(&key));
        }
        assert_eq!(map.lock(3).get(&3), None);
        assert_eq!(map.lock(5 << 7 | 5).remove(&(5 << 7 | 5)), Some(5));
        assert_eq!(map.lock(5 << 7 | 5).get(&(5 << 7 | 5)), None);
    }

    #[test]
    fn keys_that_differ_in_middle_bits_spread_over_the_shards() {
        let mut used = std::collections::HashSet::new();
        for key in 0..256u64 {
            used.insert(mix(key << 7 | 5) >> (64 - SHARDS.trailing_zeros()));
        }
        assert!(used.len() > SHARDS * 3 / 4, "{} shards used", used.len());
    }

    #[test]
    fn threads_use_the_map_at_once() {
        let map = ShardedMap::new();
        std::thread::scope(|scope| {
            for thread in 0..4u64 {
                let map = &map;
                scope.spawn(move || {
                    for i in 0..5000u64 {
                        let key = (i * 4 + thread) << 7;
                        map.lock(key).insert(key, i);
                        assert_eq!(map.lock(key).get(&key), Some(&i));
                        assert_eq!(map.lock(key).remove(&key), Some(i));
                    }
                });
            }
        });
        assert!((0..20000u64).all(|key| map.lock(key << 7).get(&(key << 7)).is_none()));
    }
}
