//! A closed pipe on standard output or standard error ends the program quietly.
//!
//! Rust ignores SIGPIPE, so a write to a pipe whose reader has gone (`caustic compare a.exr b.exr |
//! head -1`) fails with EPIPE, and `println!` turns that failure into a panic with a message and a
//! backtrace hint. [`install`] sets a panic hook that recognises exactly that panic (the standard
//! library's "failed printing to stdout" or "to stderr", from a broken pipe) and exits at once
//! without a word: with status 0 when standard output was closed (its reader took what it wanted,
//! as after `head`), and with 141, the status of a process killed by SIGPIPE (128 + 13), when
//! standard error was, since the program could not say what it did. Every other panic goes to the
//! previous hook unchanged.

/// What a panic with `message` says about a closed pipe: Some(exit status) when it is a print to a
/// closed standard output (0) or standard error (141), None for any other panic.
pub fn broken_pipe_status(message: &str) -> Option<i32> {
    let broken = message.contains("Broken pipe") || message.contains("os error 32");
    if !broken {
        return None;
    }
    if message.starts_with("failed printing to stdout") {
        Some(0)
    } else if message.starts_with("failed printing to stderr") {
        Some(141)
    } else {
        None
    }
}

/// Installs the hook (see the module documentation); call once, first thing in `main`.
pub fn install() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if let Some(status) = info.payload_as_str().and_then(broken_pipe_status) {
            std::process::exit(status);
        }
        previous(info);
    }));
}

#[cfg(test)]
mod tests {
    use super::broken_pipe_status;

    #[test]
    fn only_prints_to_a_broken_pipe_are_recognised() {
        assert_eq!(broken_pipe_status("failed printing to stdout: Broken pipe (os error 32)"), Some(0));
        assert_eq!(broken_pipe_status("failed printing to stderr: Broken pipe (os error 32)"), Some(141));
        assert_eq!(broken_pipe_status("failed printing to stdout: No space left on device (os error 28)"), None);
        assert_eq!(broken_pipe_status("index out of bounds: Broken pipe"), None);
    }
}
