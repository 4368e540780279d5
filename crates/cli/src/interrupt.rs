//! Ctrl-C and SIGTERM during `caustic render`: the first signal asks the render to stop at the next
//! safe point (between bands of a path-tracing pass, whose partial pass is then discarded, or between
//! Metropolis rounds), after which the image of the work completed so far is written, calibrated by
//! that work alone. A second signal aborts at once with exit code 130 and writes nothing more (files
//! already written stay whole: every output is written to a temporary file and renamed).
//!
//! Exit code: 130 (the shell's 128 + SIGINT) after SIGINT, SIGTERM or SIGHUP alike (the handler does not
//! tell them apart), once the image of the completed work has been written. A render interrupted
//! before any work completed writes no image (nothing would be calibrated) and also exits with 130.

use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::sync::Arc;

/// Exit code of a render stopped by SIGINT (Ctrl-C) after writing its image.
pub const EXIT_INTERRUPTED: u8 = 130;

/// The stop request shared between the signal handler and the render.
#[derive(Debug, Clone, Default)]
pub struct Interrupt {
    flag: Arc<AtomicBool>,
    signals: Arc<AtomicU8>,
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

    /// True once a stop was asked for.
    pub fn requested(&self) -> bool {
        self.flag.load(Ordering::SeqCst)
    }
}
