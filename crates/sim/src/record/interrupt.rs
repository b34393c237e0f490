//! Stopping a run cleanly on Ctrl-C.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

static INTERRUPT: Mutex<Option<Arc<AtomicBool>>> = Mutex::new(None);

/// A flag set when the user presses Ctrl-C (SIGINT; on Unix also SIGTERM and SIGHUP), for a run loop
/// to poll so that it stops early and its [`Recorder`](super::Recorder) finishes the file.
///
/// The first call installs the process's Ctrl-C handler; later calls return the same
/// flag. A second Ctrl-C while the flag is already set exits the process at once with
/// status 130, for a run that does not poll.
///
/// # Errors
/// The handler cannot be installed (another one was installed without this function,
/// or the system refused).
pub fn interrupt_flag() -> Result<Arc<AtomicBool>, ctrlc::Error> {
    let mut slot = INTERRUPT.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(flag) = slot.as_ref() {
        return Ok(Arc::clone(flag));
    }
    let flag = Arc::new(AtomicBool::new(false));
    let handler_flag = Arc::clone(&flag);
    ctrlc::set_handler(move || {
        if handler_flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    })?;
    *slot = Some(Arc::clone(&flag));
    Ok(flag)
}
