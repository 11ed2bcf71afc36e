//! The in-memory cache of prepared objects: least recently used first out,
//! bounded by the bytes the objects hold rather than by their number.

use super::prepared::PreparedObject;
use lru::LruCache;
use std::sync::Arc;

/// Prepared objects by id, under a byte budget.
pub(super) struct Cache {
    pub(super) lru: LruCache<String, Arc<PreparedObject>>,
    pub(super) bytes: usize,
    pub(super) budget: usize,
}

impl Cache {
    pub(super) fn insert(&mut self, obj: Arc<PreparedObject>) {
        if let Some(old) = self.lru.put(obj.id.clone(), obj.clone()) {
            self.bytes -= old.memory_bytes();
        }
        self.bytes += obj.memory_bytes();
        // Keep at least the newest entry even when it alone is over budget.
        while self.bytes > self.budget && self.lru.len() > 1 {
            if let Some((_, gone)) = self.lru.pop_lru() {
                self.bytes -= gone.memory_bytes();
            }
        }
    }
    pub(super) fn remove(&mut self, id: &str) {
        if let Some(gone) = self.lru.pop(id) {
            self.bytes -= gone.memory_bytes();
        }
    }
}
