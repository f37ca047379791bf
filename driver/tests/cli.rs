//! quadsim as a command: a reader that has gone away (`quadsim --list | head -1`) ends it
//! quietly with status 0, as Unix tools do (println! panicked on the closed pipe).

use std::process::{Command, Stdio};

#[test]
fn a_closed_stdout_ends_quadsim_quietly() {
    for args in [&["--list"][..], &["entries"][..], &["schedule"][..], &["schedule", "--inputs"][..]] {
        // stdout a pipe whose reading end is closed before quadsim starts: its first write fails
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_quadsim"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::from(writer))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success() && err.is_empty(), "quadsim {args:?}: {:?} {err}", out.status);
    }
}
