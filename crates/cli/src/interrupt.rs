//! Ctrl-C and SIGTERM during `caustic render`: the first signal asks the render to stop at the next
//! safe point (between bands of a path-tracing pass, whose partial pass is then discarded, or between
//! Metropolis rounds), after which the image of the work completed so far is written, calibrated by
//! that work alone, with the checkpoint that `--resume` continues from ([`crate::checkpoint`]). A
//! second signal aborts at once with exit code 130 and writes nothing more (files
//! already written stay whole: every output is written to a temporary file and renamed).
//!
//! Exit code: 130 (the shell's 128 + SIGINT) after SIGINT, SIGTERM or SIGHUP alike (the handler does not
//! tell them apart), once the image of the completed work has been written. A render interrupted
//! before any work completed writes no image (nothing would be calibrated) and also exits with 130;
//! during a phase with nothing to save that cannot stop part-way (the Metropolis bootstrap) it ends at once.

use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::sync::Arc;

/// Exit code of a render stopped by SIGINT (Ctrl-C) after writing its image.
pub const EXIT_INTERRUPTED: u8 = 130;

/// The stop request shared between the signal handler and the render.
#[derive(Debug, Clone, Default)]
pub struct Interrupt {
    flag: Arc<AtomicBool>,
    signals: Arc<AtomicU8>,
    /// Set while no work worth saving exists and nothing is being written (the Metropolis
    /// bootstrap, which cannot stop part-way): a signal then ends the process at once.
    nothing_to_save: Arc<AtomicBool>,
}

static INSTALLED: std::sync::OnceLock<Interrupt> = std::sync::OnceLock::new();

impl Interrupt {
    /// Installs the process-wide handler (once) and returns the shared request. When the handler
    /// cannot be installed, renders simply cannot be interrupted gracefully; a warning says so.
    pub fn install() -> Interrupt {
        INSTALLED
            .get_or_init(|| {
                let i = Interrupt::default();
                let h = i.clone();
                let r = ctrlc::set_handler(move || {
                    let n = h.signals.fetch_add(1, Ordering::SeqCst);
                    h.flag.store(true, Ordering::SeqCst);
                    if h.nothing_to_save.load(Ordering::SeqCst) {
                        eprintln!("\ninterrupted before any work completed: no image written");
                        std::process::exit(i32::from(EXIT_INTERRUPTED));
                    }
                    if n == 0 {
                        eprintln!("\ninterrupted: finishing the current step and writing the image of the work done so far (press Ctrl-C again to abort without writing)");
                    } else {
                        eprintln!("\naborted");
                        std::process::exit(i32::from(EXIT_INTERRUPTED));
                    }
                });
                if let Err(e) = r {
                    eprintln!("warning: cannot handle Ctrl-C ({e}); an interrupted render will be lost");
                }
                i
            })
            .clone()
    }

    /// Marks a phase with nothing to save and no file being written, during which a signal ends the
    /// process at once instead of waiting for the phase to finish.
    pub fn set_nothing_to_save(&self, yes: bool) {
        self.nothing_to_save.store(yes, Ordering::SeqCst);
    }

    /// True once a stop was asked for.
    pub fn requested(&self) -> bool {
        self.flag.load(Ordering::SeqCst)
    }
}
