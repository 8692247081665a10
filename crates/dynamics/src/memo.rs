//! A cache a model keeps behind `&self`: results of its last evaluations, which a clone starts
//! without and which equality ignores (two models that differ only in it are the same model).

use std::sync::Mutex;

/// Cached values of type `T`, behind a lock that a busy caller passes by rather than waits for.
#[derive(Default)]
pub(crate) struct Memo<T>(Mutex<T>);

impl<T: Default> Memo<T> {
    /// `f` on the cache, or `None` when another thread holds it.
    #[inline]
    pub(crate) fn try_with<R>(&self, f: impl FnOnce(&mut T) -> R) -> Option<R> {
        self.0.try_lock().ok().map(|mut guard| f(&mut guard))
    }
}

impl<T: Default> Clone for Memo<T> {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl<T> PartialEq for Memo<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl<T> std::fmt::Debug for Memo<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Memo")
    }
}
