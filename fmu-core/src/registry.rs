//! The addresses of the live objects of one kind this library handed out
//! (instances, FMU states): a pointer from the importer is dereferenced
//! only after it was found here.

use std::collections::BTreeMap;
use std::sync::Mutex;

/// The addresses of the live objects of one kind this library handed out,
/// each with its owner (an FMU state: the instance that wrote it; an
/// instance: none). A pointer is dereferenced only after it was found here,
/// so NULL, foreign and freed pointers are refused without reading the
/// memory they point to (after a free the memory may belong to someone else).
pub(crate) struct Registry(Mutex<BTreeMap<usize, usize>>);

impl Registry {
    pub(crate) const fn new() -> Self {
        Registry(Mutex::new(BTreeMap::new()))
    }

    fn map(&self) -> std::sync::MutexGuard<'_, BTreeMap<usize, usize>> {
        // A panic while the lock is held cannot leave the map inconsistent.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub(crate) fn insert<T>(&self, p: *mut T, owner: usize) {
        self.map().insert(p as usize, owner);
    }

    pub(crate) fn contains<T>(&self, p: *const T) -> bool {
        !p.is_null() && self.map().contains_key(&(p as usize))
    }

    /// Whether `p` was live; it is not any more.
    pub(crate) fn remove<T>(&self, p: *const T) -> bool {
        let mut map = self.map();
        let was = !p.is_null() && map.remove(&(p as usize)).is_some();
        Self::release_if_empty(&mut map);
        was
    }

    /// The live objects `owner` owns, unregistered.
    pub(crate) fn remove_owned_by(&self, owner: usize) -> Vec<usize> {
        let mut map = self.map();
        let owned: Vec<usize> = (map.iter())
            .filter(|&(_, &o)| o == owner)
            .map(|(&p, _)| p)
            .collect();
        owned.iter().for_each(|p| {
            map.remove(p);
        });
        Self::release_if_empty(&mut map);
        owned
    }

    fn release_if_empty(map: &mut BTreeMap<usize, usize>) {
        if map.is_empty() {
            // Free the map's node too: a static is never dropped, and a
            // library unloaded with dlclose would leak it.
            *map = BTreeMap::new();
        }
    }
}
