//! Cancellation: a flag that a long computation polls between its units of work (a
//! search's chunks, its finalists, a robust measure's samples), so that a request whose
//! client hung up or whose time ran out stops and frees its CPU slot.
//!
//! A leaf of the layers: every layer may use it, it uses none.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A cancellation flag, shared by the one who may cancel and the work that polls it.
/// [`Cancel::never`] is the flag of work nobody cancels (the CLI, tests, benches).
#[derive(Clone, Debug, Default)]
pub struct Cancel(Option<Arc<AtomicBool>>);

impl Cancel {
    /// A flag that can be set with [`Cancel::cancel`].
    pub fn new() -> Self {
        Cancel(Some(Arc::new(AtomicBool::new(false))))
    }

    /// A flag that is never set.
    pub const fn never() -> Self {
        Cancel(None)
    }

    /// Asks the work to stop; it stops at its next poll.
    pub fn cancel(&self) {
        if let Some(flag) = &self.0 {
            flag.store(true, Ordering::Release);
        }
    }

    /// Whether the work should stop now.
    #[inline]
    pub fn is_cancelled(&self) -> bool {
        self.0.as_ref().is_some_and(|f| f.load(Ordering::Acquire))
    }
}

#[cfg(test)]
mod tests {
    use super::Cancel;

    #[test]
    fn a_clone_sees_the_cancel_and_never_stays_unset() {
        let flag = Cancel::new();
        let seen_by_work = flag.clone();
        assert!(!seen_by_work.is_cancelled());
        flag.cancel();
        assert!(seen_by_work.is_cancelled());
        let never = Cancel::never();
        never.cancel();
        assert!(!never.is_cancelled());
    }
}
