//! The one-line message of an error with its chain of causes, each said once.
//!
//! Some errors already quote their cause in their own message (a scene file that cannot be read says
//! why, and keeps the `io::Error` as its source); printing the chain naively repeated it
//! (`stream did not contain valid UTF-8: stream did not contain valid UTF-8`).

/// `error: cause: cause's cause ...`, leaving out a cause whose text the message so far contains.
pub fn one_line(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::Context;

    #[test]
    fn a_cause_quoted_by_its_error_is_said_once() {
        let io = std::io::Error::new(std::io::ErrorKind::InvalidData, "stream did not contain valid UTF-8");
        let e = pathspace::scene::SceneError::Read { file: "bad.ron".into(), source: io };
        let msg = one_line(&anyhow::Error::new(e));
        assert_eq!(msg, "bad.ron: cannot read the scene file: stream did not contain valid UTF-8");
        // Causes that are not quoted are all kept, in order.
        let e = Err::<(), _>(std::io::Error::other("disk full")).context("cannot write out.exr").unwrap_err();
        assert_eq!(one_line(&e), "cannot write out.exr: disk full");
    }
}
