//! The iceoryx2 domain of a run (its resource prefix and configuration, stale-resource
//! cleanup) and the links between the agents.

use std::time::Duration;

use iceoryx2::prelude::*;
use iceoryx2_bb_posix::shared_memory::SharedMemory;

use super::{Ipc, TransportError, backend};

/// An isolated iceoryx2 domain: the file prefix of every shared-memory segment, node and
/// service file. Runs in different domains never see each other.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Domain {
    prefix: String,
}

impl Domain {
    /// The domain of `formation run` when none is given.
    pub const DEFAULT_PREFIX: &'static str = "formation_";

    /// A domain with the given file prefix (ASCII letters, digits, `_`, `-`, `.`).
    ///
    /// # Errors
    /// [`TransportError::Backend`] if the prefix is empty, too long or holds other
    /// characters.
    pub fn new(prefix: &str) -> Result<Self, TransportError> {
        let ok = !prefix.is_empty()
            && prefix.len() <= 64
            && prefix
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'.'));
        if ok {
            Ok(Self {
                prefix: prefix.to_owned(),
            })
        } else {
            Err(TransportError::Backend(format!(
                "domain prefix {prefix:?} must be 1..=64 characters of [A-Za-z0-9_.-]"
            )))
        }
    }

    /// A fresh domain unique to this process and instant, starting with `stem`
    /// (for tests and parallel runs).
    ///
    /// # Errors
    /// As [`Domain::new`].
    pub fn unique(stem: &str) -> Result<Self, TransportError> {
        Self::new(&format!("{stem}_{}_", unique_token()))
    }

    /// The file prefix.
    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    /// The iceoryx2 configuration of this domain.
    ///
    /// # Errors
    /// [`TransportError::Backend`] if iceoryx2 refuses the prefix.
    pub fn config(&self) -> Result<Config, TransportError> {
        let mut config = Config::default();
        config.global.prefix = FileName::new(self.prefix.as_bytes()).map_err(backend)?;
        Ok(config)
    }

    /// Removes the stale resources (shared memory, node and service files) of every dead
    /// node in this domain, for example those of a run whose processes were killed.
    /// Returns how many dead nodes were cleaned up.
    ///
    /// # Errors
    /// [`TransportError::Backend`] if the nodes cannot be listed.
    pub fn cleanup_stale(&self) -> Result<usize, TransportError> {
        let config = self.config()?;
        let mut dead = Vec::new();
        Node::<Ipc>::list(&config, |state| {
            if let NodeState::Dead(view) = state {
                dead.push(view);
            }
            CallbackProgression::Continue
        })
        .map_err(backend)?;
        let mut cleaned = 0;
        for view in dead {
            // Blocking: another thread of this process may be cleaning up concurrently
            // (iceoryx2 allows one cleanup at a time per process).
            if view
                .blocking_remove_stale_resources(Duration::from_secs(2))
                .is_ok()
            {
                cleaned += 1;
            }
        }
        Ok(cleaned)
    }

    /// Releases what a finished domain leaves behind: the stale resources of its dead
    /// nodes, then, if no node of the domain is left (alive or dead), iceoryx2's
    /// management segment of the domain (a small shared-memory object holding a node
    /// counter, which iceoryx2 creates with the first node and never removes). Returns
    /// whether the segment was removed; with a node still present it stays, and
    /// nothing else is touched.
    ///
    /// Call it when every endpoint of the domain is dropped ([`run_threads`](super::run::run_threads) and
    /// [`run_processes`](super::run::run_processes) do). Another run that starts in the same domain at that
    /// very moment only gets a fresh counter.
    ///
    /// # Errors
    /// [`TransportError::Backend`] if the nodes cannot be listed or the segment cannot
    /// be removed.
    pub fn release(&self) -> Result<bool, TransportError> {
        self.cleanup_stale()?;
        if self.node_counts()? != (0, 0) {
            return Ok(false);
        }
        let mut removed = false;
        for name in self.management_segments() {
            removed |= SharedMemory::remove(&name).map_err(backend)?;
        }
        Ok(removed)
    }

    /// The names of this domain's iceoryx2 management segments present now
    /// (`<prefix><hash>_node.<version>.global_mgmt`, one per iceoryx2 version).
    pub fn management_segments(&self) -> Vec<FileName> {
        SharedMemory::list()
            .into_iter()
            .filter(|name| self.is_management_segment(name.as_bytes()))
            .collect()
    }

    fn is_management_segment(&self, name: &[u8]) -> bool {
        let Some(rest) = name.strip_prefix(self.prefix.as_bytes()) else {
            return false;
        };
        // The hash keeps a domain whose prefix merely starts with ours apart.
        let Some((hash, tail)) = rest.split_at_checked(40) else {
            return false;
        };
        hash.iter().all(u8::is_ascii_hexdigit)
            && tail.starts_with(b"_node.")
            && tail.ends_with(b".global_mgmt")
    }

    /// Counts the nodes of this domain by state: `(alive, dead)`.
    ///
    /// # Errors
    /// [`TransportError::Backend`] if the nodes cannot be listed.
    pub fn node_counts(&self) -> Result<(usize, usize), TransportError> {
        let config = self.config()?;
        let (mut alive, mut dead) = (0, 0);
        Node::<Ipc>::list(&config, |state| {
            match state {
                NodeState::Alive(_) => alive += 1,
                NodeState::Dead(_) => dead += 1,
                _ => {}
            }
            CallbackProgression::Continue
        })
        .map_err(backend)?;
        Ok((alive, dead))
    }
}

/// A token unique to this process and call: process id, a per-process counter and the
/// clock's nanoseconds.
pub fn unique_token() -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    format!("{}x{n}x{nanos:x}", std::process::id())
}

/// Who reads whom: `neighbors[i]` are the agents whose messages agent `i` reads, the
/// union over every topology the run switches through.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Links {
    neighbors: Vec<Vec<u32>>,
    readers: Vec<Vec<u32>>,
}

impl Links {
    /// The links of a network from each agent's in-neighbour list.
    ///
    /// # Errors
    /// [`TransportError::Backend`] if a neighbour index is out of range or an agent
    /// lists itself.
    pub fn new(neighbors: Vec<Vec<u32>>) -> Result<Self, TransportError> {
        let n = neighbors.len();
        let mut readers = vec![Vec::new(); n];
        let mut neighbors = neighbors;
        for (i, list) in neighbors.iter_mut().enumerate() {
            list.sort_unstable();
            list.dedup();
            for &j in list.iter() {
                let reader = u32::try_from(i).map_err(backend)?;
                let Some(r) = readers.get_mut(j as usize) else {
                    return Err(TransportError::Backend(format!(
                        "agent {i} lists neighbour {j}, but the network has {n} agents"
                    )));
                };
                if j == reader {
                    return Err(TransportError::Backend(format!(
                        "agent {i} lists itself as its neighbour"
                    )));
                }
                r.push(reader);
            }
        }
        Ok(Self { neighbors, readers })
    }

    /// The links of an undirected graph given by its edges.
    ///
    /// # Errors
    /// As [`Links::new`].
    pub fn undirected(agents: usize, edges: &[(u32, u32)]) -> Result<Self, TransportError> {
        let mut neighbors = vec![Vec::new(); agents];
        for &(a, b) in edges {
            for (x, y) in [(a, b), (b, a)] {
                neighbors
                    .get_mut(x as usize)
                    .ok_or_else(|| {
                        TransportError::Backend(format!(
                            "edge ({a}, {b}) names an agent beyond {agents}"
                        ))
                    })?
                    .push(y);
            }
        }
        Self::new(neighbors)
    }

    /// Number of agents.
    pub fn agents(&self) -> usize {
        self.neighbors.len()
    }

    /// The agents that `agent` reads.
    pub fn neighbors(&self, agent: u32) -> &[u32] {
        self.neighbors
            .get(agent as usize)
            .map_or(&[], Vec::as_slice)
    }

    /// The agents that read `agent`.
    pub fn readers(&self, agent: u32) -> &[u32] {
        self.readers.get(agent as usize).map_or(&[], Vec::as_slice)
    }

    pub(super) fn max_in_degree(&self) -> usize {
        self.neighbors.iter().map(Vec::len).max().unwrap_or(0)
    }

    pub(super) fn max_out_degree(&self) -> usize {
        self.readers.iter().map(Vec::len).max().unwrap_or(0)
    }
}
